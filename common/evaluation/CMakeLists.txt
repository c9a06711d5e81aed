# The whole cell in one process (simulator, sensor pipeline, servo, strategies wired
# directly, no DDS): fast, deterministic evaluation of the strategies; and cell-eval's
# campaigns of them (cases, trials on worker threads, the table).
add_library(cell_evaluation src/in_process_cell.cpp src/campaign.cpp)
target_include_directories(cell_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_evaluation
  PUBLIC cell::sim cell::sensing cell::motion cell::control cell::kinematics cell::learning cell::core Eigen3::Eigen
    Threads::Threads
  PRIVATE cell::warnings)
target_compile_features(cell_evaluation PUBLIC cxx_std_17)
add_library(cell::evaluation ALIAS cell_evaluation)
