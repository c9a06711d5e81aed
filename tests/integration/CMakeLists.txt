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

# cellctl: topics, echo, rate, record/play on a private domain. The probe type is defined
# only here (test-only IDL), so cellctl can decode it only from the wire.
set(cellctl_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/cellctl_probe)
file(WRITE ${cellctl_probe_dir}/cellctl_probe.idl [=[
module probe {
enum Color { RED, GREEN, BLUE };
struct Stamp { unsigned long long seq; long long stamp_ns; };
struct Probe { Stamp header; Color color; double gains[3]; string<32> name; sequence<long> counts; boolean ok; };
};
]=])
add_custom_command(
  OUTPUT ${cellctl_probe_dir}/cellctl_probe.cxx ${cellctl_probe_dir}/cellctl_probePubSubTypes.cxx ${cellctl_probe_dir}/cellctl_probeTypeObject.cxx
  COMMAND ${FASTDDSGEN} -cs -typeobject -replace -d ${cellctl_probe_dir} ${cellctl_probe_dir}/cellctl_probe.idl
  DEPENDS ${cellctl_probe_dir}/cellctl_probe.idl VERBATIM)
find_package(SQLite3 REQUIRED)
add_executable(integration_cellctl test_cellctl.cpp ${cellctl_probe_dir}/cellctl_probe.cxx
  ${cellctl_probe_dir}/cellctl_probePubSubTypes.cxx ${cellctl_probe_dir}/cellctl_probeTypeObject.cxx)
target_include_directories(integration_cellctl PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_include_directories(integration_cellctl SYSTEM PRIVATE ${cellctl_probe_dir})
target_link_libraries(integration_cellctl PRIVATE cell::dds SQLite::SQLite3 GTest::gtest_main)
# our warnings on the test itself, not on the generated probe code
set_source_files_properties(test_cellctl.cpp PROPERTIES
  COMPILE_OPTIONS "-Wall;-Wextra;-Wpedantic;-Wshadow;-Wnon-virtual-dtor;-Wconversion;-Wno-sign-conversion")
target_compile_definitions(integration_cellctl PRIVATE
  CELL_SERVICES_DIR="${CMAKE_BINARY_DIR}/services"
  CELL_CONFIG_FILE="${PROJECT_SOURCE_DIR}/deploy/config/cell-sim.yaml"
  CELL_TEST_LOG_DIR="${CMAKE_BINARY_DIR}/test-logs")
add_dependencies(integration_cellctl cellctl cell-sim cell-sensor cell-motion)
gtest_discover_tests(integration_cellctl PROPERTIES RUN_SERIAL TRUE TIMEOUT 120 LABELS integration)

add_executable(integration_phase2 test_phase2_processes.cpp)
target_include_directories(integration_phase2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(integration_phase2 PRIVATE cell::dds cell::evaluation GTest::gtest_main cell::warnings)
target_compile_definitions(integration_phase2 PRIVATE
  CELL_SERVICES_DIR="${CMAKE_BINARY_DIR}/services"
  CELL_CONFIG_DIR="${PROJECT_SOURCE_DIR}/deploy/config"
  CELL_TEST_LOG_DIR="${CMAKE_BINARY_DIR}/test-logs")
add_dependencies(integration_phase2 cell-sim cell-sensor cell-motion cell-force)
gtest_discover_tests(integration_phase2 PROPERTIES RUN_SERIAL TRUE TIMEOUT 300 LABELS integration)
