# A program of an integrator's, out of the cell's tree: the installed package only.
cmake_minimum_required(VERSION 3.22)
project(cell_consumer LANGUAGES CXX)
find_package(cell 0.1 REQUIRED)
add_executable(c_surface_step c_surface_step.cpp)
target_link_libraries(c_surface_step PRIVATE cell::control)
