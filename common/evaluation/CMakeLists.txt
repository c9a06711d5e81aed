# The whole cell in one process (simulator, sensor pipeline, servo, strategies wired
# directly, no DDS): fast, deterministic evaluation of the strategies.
add_library(cell_evaluation src/in_process_cell.cpp)
target_include_directories(cell_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_evaluation
  PUBLIC cell::sim cell::sensing cell::motion cell::control cell::kinematics cell::core Eigen3::Eigen
  PRIVATE cell::warnings)
target_compile_features(cell_evaluation PUBLIC cxx_std_17)
add_library(cell::evaluation ALIAS cell_evaluation)
