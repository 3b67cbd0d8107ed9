# `aerondt run` on the command line (label cli_run): exit codes, an --out
# whose name holds shell syntax (the plot step runs no shell), the refusal
# of a non-empty --out and of a --resume of another mission, SIGTERM and
# SIGHUP as a safe stop (exit 130), --map replacing the mission's <Map file>.
if(TARGET aerondt_plugin_sim AND TARGET aerondt_plugin_contact_controller)
  foreach(_case out_shell_syntax out_not_empty sigterm sighup map_override)
    add_test(NAME cli_run.${_case}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_run_cli.sh ${_case} $<TARGET_FILE:aerondt>
              ${PROJECT_SOURCE_DIR}/missions/paper_single_point.xml
              ${CMAKE_CURRENT_BINARY_DIR}/${_case})
    set_tests_properties(cli_run.${_case} PROPERTIES LABELS cli_run TIMEOUT 120)
  endforeach()
endif()

# --log-rate and --log-compress (issue 15, item 4): GoogleTest driving the
# aerondt binary on the paper mission (label cli_run, tests cli_run.LogOptions*).
if(TARGET aerondt_campaign AND TARGET aerondt_plugin_sim AND TARGET aerondt_plugin_contact_controller
   AND TARGET aerondt_plugin_ut_thickness)
  find_package(ZLIB REQUIRED)
  add_executable(test_cli_log_options test_log_options.cpp)
  target_link_libraries(test_cli_log_options PRIVATE aerondt_campaign ZLIB::ZLIB GTest::gtest_main)
  target_include_directories(test_cli_log_options PRIVATE ${PROJECT_SOURCE_DIR}/tests/campaign)
  target_compile_definitions(test_cli_log_options PRIVATE
    AERONDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AERONDT_EXE="$<TARGET_FILE:aerondt>"
    AERONDT_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out")
  aerondt_warnings(test_cli_log_options)
  add_dependencies(test_cli_log_options aerondt aerondt_plugin_sim aerondt_plugin_contact_controller
    aerondt_plugin_ut_thickness)
  gtest_discover_tests(test_cli_log_options TEST_PREFIX "cli_run." DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS cli_run TIMEOUT 120)
endif()
