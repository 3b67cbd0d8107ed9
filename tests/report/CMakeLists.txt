# report.html (label report). test_report_html: the generator's data part
# in-process (model, escaping, traces, libraries). report.browser_*: the page
# in headless Chromium (tests/report/test_report_browser.sh): no JavaScript
# error, a marker and a row per target, a screenshot in this build folder;
# skipped (exit 77) without chromium, libjs-three or libjs-chart.js.
if(NOT TARGET aerondt_report_html)
  return()
endif()
add_executable(test_report_html test_report_html.cpp)
target_link_libraries(test_report_html PRIVATE aerondt_report_html GTest::gtest_main)
aerondt_warnings(test_report_html)
gtest_discover_tests(test_report_html DISCOVERY_TIMEOUT 60 PROPERTIES LABELS report TIMEOUT 60)

if(TARGET aerondt_plugin_sim AND TARGET aerondt_plugin_contact_controller AND TARGET aerondt_plugin_ut_thickness
   AND TARGET aerondt_plugin_octomap_ingest AND TARGET aerondt_plugin_ompl_planner)
  foreach(_case survey module nolibs)
    add_test(NAME report.browser_${_case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_report_browser.sh ${_case} $<TARGET_FILE:aerondt>
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/browser_${_case})
    set_tests_properties(report.browser_${_case} PROPERTIES LABELS report TIMEOUT 180
      SKIP_RETURN_CODE 77)
  endforeach()
endif()
