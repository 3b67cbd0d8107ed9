# cmake -DAERONDT=.. -DWORLD=.. -DCOMMITTED=.. -DGENERATED=.. -P check_map.cmake
# Fails when COMMITTED (maps/NAME.pcd) differs from what
# `aerondt sim scan WORLD` writes today.
cmake_minimum_required(VERSION 3.22)
if(NOT EXISTS ${WORLD})
  message(FATAL_ERROR "${COMMITTED} has no world: ${WORLD} does not exist (maps/NAME.pcd is the "
                      "scan of sim/worlds/NAME.xml)")
endif()
get_filename_component(dir ${GENERATED} DIRECTORY)
file(MAKE_DIRECTORY ${dir})
execute_process(COMMAND ${AERONDT} sim scan ${WORLD} --out ${GENERATED}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "aerondt sim scan ${WORLD} failed (${rc}):\n${out}${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${COMMITTED} ${GENERATED}
                RESULT_VARIABLE diff)
if(NOT diff EQUAL 0)
  file(STRINGS ${COMMITTED} c_points REGEX "^POINTS ")
  file(STRINGS ${GENERATED} g_points REGEX "^POINTS ")
  get_filename_component(world_rel ${WORLD} NAME)
  get_filename_component(map_rel ${COMMITTED} NAME)
  message(FATAL_ERROR "${COMMITTED} is not the scan of ${WORLD} any more (committed: ${c_points}; "
                      "scanned now: ${g_points}). Regenerate it:\n"
                      "  aerondt sim scan sim/worlds/${world_rel} --out maps/${map_rel}\n"
                      "(generated: ${GENERATED})")
endif()
message(STATUS "${COMMITTED} matches ${WORLD}")
