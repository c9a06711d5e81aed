add_library(cell_kinematics src/scara.cpp)
target_include_directories(cell_kinematics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_kinematics PUBLIC Eigen3::Eigen cell::core PRIVATE cell::warnings)
add_library(cell::kinematics ALIAS cell_kinematics)
