# Framework unit tests (label: framework): value types, Status/Result, params, registry,
# executor, logs, and the loader against real fixture libraries.
add_subdirectory(fixtures)

add_executable(test_framework
  test_types.cpp
  test_status.cpp
  test_params.cpp
  test_registry.cpp
  test_executor.cpp
  test_logs.cpp
  test_loader.cpp
  test_no_alloc.cpp)
target_link_libraries(test_framework PRIVATE aerondt::framework GTest::gtest_main
  nlohmann_json::nlohmann_json)
target_compile_definitions(test_framework PRIVATE
  AERONDT_FIXTURE_PLUGIN_DIR="${AERONDT_FIXTURE_PLUGIN_DIR}")
add_dependencies(test_framework ${AERONDT_FIXTURE_TARGETS} aerondt_fixture_dep)
aerondt_warnings(test_framework)
gtest_discover_tests(test_framework DISCOVERY_TIMEOUT 120 PROPERTIES LABELS framework)
