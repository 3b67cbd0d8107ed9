add_executable(test_targets_file test_targets_file.cpp)
target_link_libraries(test_targets_file PRIVATE aerondt::framework GTest::gtest_main)
aerondt_warnings(test_targets_file)
gtest_discover_tests(test_targets_file DISCOVERY_TIMEOUT 120 PROPERTIES LABELS perception)

# `aerondt targets` marks the targets infeasible on the map (the duct room's scan).
if(TARGET aerondt_plugin_target_extractor AND TARGET aerondt_plugin_octomap_ingest)
  add_test(NAME targets_file.cli_marks_infeasible
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_targets_feasibility.sh $<TARGET_FILE:aerondt>
            ${PROJECT_SOURCE_DIR}/maps/paper_duct.pcd ${CMAKE_CURRENT_BINARY_DIR}/cli_feasibility)
  set_tests_properties(targets_file.cli_marks_infeasible PROPERTIES LABELS perception TIMEOUT 60)
endif()
