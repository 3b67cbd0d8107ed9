# Tests of the map ingestion plugin (label perception). The real clouds are
# optional: tests that need them skip when the directory is absent.
add_executable(test_octomap_ingest
  test_fast_insertion.cpp
  test_cloud_io.cpp
  test_bad_input.cpp
  test_component.cpp
  test_pcd_robustness.cpp
  test_alloc_failure.cpp
  fixtures.cpp)
target_include_directories(test_octomap_ingest PRIVATE
  ${CMAKE_SOURCE_DIR}/plugins/octomap_ingest ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_octomap_ingest PRIVATE aerondt_octomap_ingest_static GTest::gtest_main aerondt_test_support)
aerondt_warnings(test_octomap_ingest)
gtest_discover_tests(test_octomap_ingest DISCOVERY_TIMEOUT 120 PROPERTIES LABELS perception)
