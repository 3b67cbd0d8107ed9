# Robustness campaigns (label campaign): `aerondt campaign` on short
# campaigns of the paper experiment, each test in its own output folder
# (ctest -j2). The VARY parsing and drawing and the ground-truth verdict are
# unit-tested in-process.
if(NOT TARGET aerondt_campaign OR NOT TARGET aerondt_plugin_sim)
  return()
endif()
add_executable(test_campaign test_vary.cpp test_truth_safety.cpp test_judge.cpp test_campaign_cli.cpp
  test_supervisor_faults.cpp test_envelope_corners.cpp)
target_link_libraries(test_campaign PRIVATE aerondt_campaign GTest::gtest_main)
target_compile_definitions(test_campaign PRIVATE
  AERONDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AERONDT_EXE="$<TARGET_FILE:aerondt>"
  AERONDT_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
aerondt_warnings(test_campaign)
add_dependencies(test_campaign aerondt)
foreach(_p sim contact_controller ut_thickness)
  if(TARGET aerondt_plugin_${_p})
    add_dependencies(test_campaign aerondt_plugin_${_p})
  endif()
endforeach()
gtest_discover_tests(test_campaign DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS campaign TIMEOUT 300)
