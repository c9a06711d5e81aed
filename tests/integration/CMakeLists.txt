# Multi-process tests: the real service executables on a private DDS domain.
add_executable(integration_phase1 test_phase1_processes.cpp)
target_include_directories(integration_phase1 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(integration_phase1 PRIVATE cell::dds GTest::gtest_main cell::warnings)
target_compile_definitions(integration_phase1 PRIVATE
  CELL_SERVICES_DIR="${CMAKE_BINARY_DIR}/services"
  CELL_CONFIG_FILE="${PROJECT_SOURCE_DIR}/deploy/config/cell-sim.yaml"
  CELL_TEST_LOG_DIR="${CMAKE_BINARY_DIR}/test-logs")
add_dependencies(integration_phase1 cell-sim cell-sensor cell-motion cell-force)
# One test at a time: each starts four 1 kHz processes on a 2-core machine.
gtest_discover_tests(integration_phase1 PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS integration)

add_executable(integration_service_config test_service_config.cpp)
target_link_libraries(integration_service_config PRIVATE GTest::gtest_main cell::warnings)
target_compile_definitions(integration_service_config PRIVATE
  CELL_SERVICES_DIR="${CMAKE_BINARY_DIR}/services"
  CELL_CONFIG_FILE="${PROJECT_SOURCE_DIR}/deploy/config/cell-sim.yaml"
  CELL_TEST_LOG_DIR="${CMAKE_BINARY_DIR}/test-logs")
add_dependencies(integration_service_config cell-sim cell-sensor cell-motion cell-force)
gtest_discover_tests(integration_service_config PROPERTIES LABELS integration)

add_executable(integration_learning test_learning_processes.cpp)
target_include_directories(integration_learning PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(integration_learning PRIVATE cell::dds cell::learning GTest::gtest_main cell::warnings)
target_compile_definitions(integration_learning PRIVATE
  CELL_SERVICES_DIR="${CMAKE_BINARY_DIR}/services"
  CELL_CONFIG_FILE="${PROJECT_SOURCE_DIR}/deploy/config/cell-sim.yaml"
  CELL_TEST_LOG_DIR="${CMAKE_BINARY_DIR}/test-logs")
add_dependencies(integration_learning cell-sim cell-sensor cell-motion cell-force cell-learn)
gtest_discover_tests(integration_learning PROPERTIES RUN_SERIAL TRUE TIMEOUT 180 LABELS integration)
