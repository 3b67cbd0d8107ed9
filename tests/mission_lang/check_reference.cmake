# Fails when the committed missions/REFERENCE.md differs from the generated one.
execute_process(COMMAND ${AERONDT} mission-reference --out ${GENERATED} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "aerondt mission-reference failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${COMMITTED} ${GENERATED} RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  message(FATAL_ERROR "missions/REFERENCE.md is out of date: regenerate it with\n"
                      "  aerondt mission-reference --out missions/REFERENCE.md\n"
                      "(generated: ${GENERATED})")
endif()
