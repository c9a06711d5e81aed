add_library(cell_motion src/servo.cpp src/cycle_pacer.cpp)
target_include_directories(cell_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_motion PUBLIC cell::kinematics cell::core PRIVATE cell::warnings)
add_library(cell::motion ALIAS cell_motion)
