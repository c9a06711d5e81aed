cmake_minimum_required(VERSION 3.22)
project(cell_controller VERSION 0.1.0 LANGUAGES CXX)

# A Release build unless the user asks otherwise: the services run 1 kHz loops.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

# OFF: a cell for the real devices' machine, without the simulator. Not built then: the
# simulator (cell::sim), what runs on it (cell::sim_devices, cell::evaluation, the
# calibration procedure's in-process adapter), cell-sim, cell-eval, cell-calibrate, the
# simulated drivers, and the test suite (it runs the cell against the simulator).
option(CELL_WITH_MUJOCO "Build the simulator (MuJoCo) and what needs it" ON)
include(CMakeDependentOption)
cmake_dependent_option(CELL_BUILD_TESTS "Build the test suite (needs CELL_WITH_MUJOCO)" ON "CELL_WITH_MUJOCO" OFF)
if(NOT CELL_WITH_MUJOCO)
  message(STATUS "CELL_WITH_MUJOCO=OFF: no simulator, real drivers only, no test suite")
endif()

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
if(CELL_WITH_MUJOCO)
  find_package(mujoco REQUIRED)
endif()
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(OpenSSL REQUIRED)  # DDS-Security: the services check their certificates before Fast DDS
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# Warnings for our own targets only (generated code is compiled without -Werror).
add_library(cell_warnings INTERFACE)
target_compile_options(cell_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wconversion -Wno-sign-conversion)
target_compile_features(cell_warnings INTERFACE cxx_std_17)
add_library(cell::warnings ALIAS cell_warnings)

# Where services find the example configuration, scenes and DDS profiles by default.
set(CELL_SOURCE_DEPLOY_DIR "${CMAKE_CURRENT_SOURCE_DIR}/deploy")

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)
add_subdirectory(deploy/dds)
add_subdirectory(deploy/systemd)

if(CELL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The installable package (docs/package.md): find_package(cell) gives the libraries below
# as cell::<name>, the in-tree alias of each, headers under include/cell. Not in it: the
# simulator's libraries, cell::introspection, cell::foxglove.
set(cell_package_targets cell_core cell_kinematics cell_motion cell_sensing cell_learning cell_control
    cell_calibration cell_device_protocols cell_drivers cell_driver_factory cell_msgs cell_dds_security
    cell_dds cell_dds_convert)
if(CELL_WITH_MUJOCO)
  list(APPEND cell_package_targets cell_sim_drivers)  # the factory's, no headers of its own
endif()
foreach(target ${cell_package_targets})
  string(REGEX REPLACE "^cell_" "" name ${target})
  set(aliased "")
  if(TARGET cell::${name})
    get_target_property(aliased cell::${name} ALIASED_TARGET)
  endif()
  if(NOT aliased STREQUAL target)
    message(FATAL_ERROR "${target} would be installed as cell::${name}, which is not its alias in the tree")
  endif()
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
endforeach()
install(TARGETS ${cell_package_targets} EXPORT cellTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(lib core kinematics motion sensing learning control calibration drivers dds)
  install(DIRECTORY common/${lib}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          PATTERN calibration_procedure.hpp EXCLUDE)  # cell::calibration_procedure is not installed
endforeach()
install(EXPORT cellTargets NAMESPACE cell:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cell)
include(CMakePackageConfigHelpers)
configure_package_config_file(common/cellConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cellConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cell
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
# 0.x: a minor version may change the API
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cellConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cellConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cellConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cell)

install(PROGRAMS scripts/cell-pki DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY deploy/config deploy/scenes deploy/dds
        DESTINATION ${CMAKE_INSTALL_DATADIR}/cell PATTERN CMakeLists.txt EXCLUDE)
