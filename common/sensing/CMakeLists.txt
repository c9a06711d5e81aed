add_library(cell_sensing src/wrench_pipeline.cpp)
target_include_directories(cell_sensing PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cell_sensing PUBLIC cell::core Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:cell::warnings>)
add_library(cell::sensing ALIAS cell_sensing)
