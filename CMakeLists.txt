cmake_minimum_required(VERSION 3.22)
project(aerondt VERSION 0.1.0 DESCRIPTION "Autonomous aerial contact NDT framework" LANGUAGES CXX C)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(AERONDT_BUILD_TESTS "Build the test suite" ON)
option(AERONDT_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)
option(AERONDT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(AERONDT_WERROR "Treat warnings in project code as errors" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/framework/cmake)

# Build-tree layout mirrors the install tree: lib/libaerondt_framework.so and
# lib/aerondt/plugins/*.so, so the loader finds plugins relative to itself.
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(AERONDT_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/aerondt/plugins)
set(AERONDT_PLUGIN_BUILD_DIR ${CMAKE_BINARY_DIR}/${AERONDT_PLUGIN_INSTALL_DIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN/../..")
# Install components: everything is "sdk" (framework, sim, headers, CMake
# package, the `aerondt` command, data) except plugin libraries, which
# aerondt_add_plugin puts in "plugins". `cmake --install build --component sdk`
# gives a bare SDK.
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME sdk)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(octomap REQUIRED)
find_package(Threads REQUIRED)

include(AerondtWarnings)
include(AerondtPlugin)

add_subdirectory(framework)
add_subdirectory(sim)
add_subdirectory(plugins)
add_subdirectory(tools)

if(AERONDT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

include(CMakePackageConfigHelpers)
configure_package_config_file(framework/cmake/aerondtConfig.cmake.in
  ${CMAKE_BINARY_DIR}/aerondtConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerondt)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/aerondtConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/aerondtConfig.cmake ${CMAKE_BINARY_DIR}/aerondtConfigVersion.cmake
  framework/cmake/AerondtPlugin.cmake framework/cmake/AerondtWarnings.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerondt)
install(EXPORT aerondtTargets NAMESPACE aerondt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aerondt)
