add_library(cell_calibration src/sensor_frame.cpp)
target_include_directories(cell_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cell_calibration PUBLIC Eigen3::Eigen cell::core PRIVATE cell::warnings)
add_library(cell::calibration ALIAS cell_calibration)
