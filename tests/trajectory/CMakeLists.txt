add_executable(test_min_snap test_min_snap.cpp)
target_link_libraries(test_min_snap PRIVATE aerondt::framework GTest::gtest_main)
aerondt_warnings(test_min_snap)
gtest_discover_tests(test_min_snap DISCOVERY_TIMEOUT 120 PROPERTIES LABELS controller)
