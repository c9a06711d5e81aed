add_library(cell_drivers src/factory.cpp src/netft.cpp src/sim_drivers.cpp)
target_include_directories(cell_drivers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_drivers PUBLIC cell::sensing cell::kinematics cell::core cell::dds PRIVATE cell::warnings)
add_library(cell::drivers ALIAS cell_drivers)
