# The devices' wire formats, free of DDS and sockets: the drivers and cell-sim's emulators of
# the devices share them.
add_library(cell_device_protocols src/bcap_codec.cpp src/netft_protocol.cpp)
target_include_directories(cell_device_protocols PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_device_protocols PUBLIC cell::sensing cell::kinematics cell::core PRIVATE cell::warnings)
add_library(cell::device_protocols ALIAS cell_device_protocols)

# The device interfaces and the real drivers: no DDS.
add_library(cell_drivers src/netft.cpp src/bcap.cpp)
target_include_directories(cell_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_drivers PUBLIC cell::device_protocols cell::sensing cell::kinematics cell::core
  PRIVATE cell::warnings)
add_library(cell::drivers ALIAS cell_drivers)

# The simulated drivers: cell-sim's devices reached over DDS.
add_library(cell_sim_drivers src/sim_drivers.cpp)
target_include_directories(cell_sim_drivers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cell_sim_drivers PUBLIC cell::drivers cell::dds PRIVATE cell::warnings)
add_library(cell::sim_drivers ALIAS cell_sim_drivers)

# A driver by configuration, any of them.
add_library(cell_driver_factory src/factory.cpp)
target_include_directories(cell_driver_factory PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cell_driver_factory PUBLIC cell::drivers PRIVATE cell::sim_drivers cell::warnings)
add_library(cell::driver_factory ALIAS cell_driver_factory)
