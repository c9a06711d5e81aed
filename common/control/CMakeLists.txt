add_library(cell_control
  src/parameters.cpp
  src/strategy.cpp
  src/move.cpp
  src/guarded.cpp
  src/active_compliance.cpp
  src/c_surface_law.cpp
  src/insertion_monitor.cpp
  src/c_surface.cpp
  src/hybrid.cpp
  src/task_supervisor.cpp
  src/task_runner.cpp
  src/force_config.cpp
  src/follow.cpp
  src/screw.cpp)
target_include_directories(cell_control PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cell_control PUBLIC cell::kinematics cell::motion cell::core cell::learning Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:cell::warnings>)
add_library(cell::control ALIAS cell_control)
