add_library(cell_motion src/servo.cpp src/cycle_pacer.cpp)
target_include_directories(cell_motion PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cell_motion PUBLIC cell::kinematics cell::core PRIVATE $<BUILD_INTERFACE:cell::warnings>)
add_library(cell::motion ALIAS cell_motion)
