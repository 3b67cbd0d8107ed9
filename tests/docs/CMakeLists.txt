# Documentation checks (label docs): every XML snippet in README.md and
# missions/REFERENCE.md validates with `aerondt validate`; the shipped maps
# are what `aerondt sim scan` makes of their worlds today.
add_test(NAME docs.xml_snippets_validate
  COMMAND ${CMAKE_COMMAND} -DAERONDT=$<TARGET_FILE:aerondt>
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/snippets
          "-DDOCS=README.md;missions/REFERENCE.md"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_snippets.cmake)
set_tests_properties(docs.xml_snippets_validate PROPERTIES LABELS docs)

# Each shipped map is exactly what `aerondt sim scan` makes of its world now:
# a world edited without regenerating its map fails here, with the command.
file(GLOB _maps CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/maps/*.pcd)
foreach(_map ${_maps})
  get_filename_component(_name ${_map} NAME_WE)
  add_test(NAME docs.map_matches_world_${_name}
    COMMAND ${CMAKE_COMMAND} -DAERONDT=$<TARGET_FILE:aerondt>
            -DWORLD=${PROJECT_SOURCE_DIR}/sim/worlds/${_name}.xml -DCOMMITTED=${_map}
            -DGENERATED=${CMAKE_CURRENT_BINARY_DIR}/maps/${_name}.pcd
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_map.cmake)
  set_tests_properties(docs.map_matches_world_${_name} PROPERTIES LABELS docs TIMEOUT 300)
endforeach()
