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
