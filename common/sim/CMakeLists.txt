# The simulated cell (MuJoCo). DDS-free: cell-sim and cell-eval wrap it.
add_library(cell_sim src/cell_sim.cpp src/contact_prefilter.cpp src/sim_config.cpp)
target_include_directories(cell_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_sim
  PUBLIC cell::core cell::kinematics Eigen3::Eigen
  PRIVATE mujoco::mujoco cell::warnings)
target_compile_features(cell_sim PUBLIC cxx_std_17)
add_library(cell::sim ALIAS cell_sim)
