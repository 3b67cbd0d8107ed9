# ApproachPlanner "ompl" (label planning).
add_executable(test_ompl_planner test_ompl_planner.cpp test_smooth.cpp)
target_include_directories(test_ompl_planner SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(test_ompl_planner PRIVATE aerondt_ompl_planner_static ${OCTOMAP_LIBRARIES}
  GTest::gtest_main)
aerondt_warnings(test_ompl_planner)
gtest_discover_tests(test_ompl_planner DISCOVERY_TIMEOUT 120 PROPERTIES LABELS planning)
# The plugin library itself is loaded by one test.
add_dependencies(test_ompl_planner aerondt_plugin_ompl_planner)
target_compile_definitions(test_ompl_planner PRIVATE
  AERONDT_OMPL_PLANNER_MODULE="$<TARGET_FILE:aerondt_plugin_ompl_planner>")
