# The devices' wire formats, free of DDS and sockets: the drivers and cell-sim's emulators of
# the devices share them.
add_library(cell_device_protocols src/bcap_codec.cpp src/netft_protocol.cpp)
target_include_directories(cell_device_protocols PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cell_device_protocols PUBLIC cell::sensing cell::kinematics cell::core PRIVATE $<BUILD_INTERFACE:cell::warnings>)
add_library(cell::device_protocols ALIAS cell_device_protocols)

# The device interfaces and the real drivers: no DDS.
add_library(cell_drivers src/netft.cpp src/bcap.cpp)
target_include_directories(cell_drivers PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cell_drivers PUBLIC cell::device_protocols cell::sensing cell::kinematics cell::core
  PRIVATE $<BUILD_INTERFACE:cell::warnings>)
add_library(cell::drivers ALIAS cell_drivers)

# The simulated drivers: cell-sim's devices reached over DDS. A build without the simulator
# (CELL_WITH_MUJOCO=OFF) has no cell-sim to reach, so no simulated drivers either.
if(CELL_WITH_MUJOCO)
  add_library(cell_sim_drivers src/sim_drivers.cpp)
  target_include_directories(cell_sim_drivers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(cell_sim_drivers PUBLIC cell::drivers cell::dds PRIVATE $<BUILD_INTERFACE:cell::warnings>)
  add_library(cell::sim_drivers ALIAS cell_sim_drivers)
endif()

# A driver by configuration, any of them (without the simulator: a simulated one is a
# configuration error naming the driver).
add_library(cell_driver_factory src/factory.cpp)
target_include_directories(cell_driver_factory PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cell_driver_factory PUBLIC cell::drivers PRIVATE $<BUILD_INTERFACE:cell::warnings>)
if(CELL_WITH_MUJOCO)
  target_link_libraries(cell_driver_factory PRIVATE cell::sim_drivers)
else()
  target_compile_definitions(cell_driver_factory PRIVATE CELL_NO_SIM_DRIVERS)
endif()
add_library(cell::driver_factory ALIAS cell_driver_factory)
