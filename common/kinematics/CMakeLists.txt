add_library(cell_kinematics src/scara.cpp)
target_include_directories(cell_kinematics PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cell_kinematics PUBLIC Eigen3::Eigen cell::core PRIVATE $<BUILD_INTERFACE:cell::warnings>)
add_library(cell::kinematics ALIAS cell_kinematics)
