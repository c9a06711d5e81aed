add_library(cell_sensing src/wrench_pipeline.cpp)
target_include_directories(cell_sensing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_sensing PUBLIC cell::core Eigen3::Eigen PRIVATE cell::warnings)
add_library(cell::sensing ALIAS cell_sensing)
