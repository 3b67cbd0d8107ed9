# Mission language tests (label mission_lang): parser/validator, control flow
# on a simulated clock with fake steps, report and resume, reference.
add_executable(test_mission_lang
  fakes.cpp test_parser.cpp test_runner.cpp test_report.cpp test_reference.cpp test_extract.cpp)
target_link_libraries(test_mission_lang PRIVATE aerondt::framework GTest::gtest_main)
aerondt_warnings(test_mission_lang)
gtest_discover_tests(test_mission_lang DISCOVERY_TIMEOUT 120 PROPERTIES LABELS mission_lang)

# missions/REFERENCE.md must be what `aerondt mission-reference` generates.
add_test(NAME mission_lang.reference_is_current
  COMMAND ${CMAKE_COMMAND} -DAERONDT=$<TARGET_FILE:aerondt>
          -DCOMMITTED=${PROJECT_SOURCE_DIR}/missions/REFERENCE.md
          -DGENERATED=${CMAKE_CURRENT_BINARY_DIR}/REFERENCE.generated.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.cmake)
set_tests_properties(mission_lang.reference_is_current PROPERTIES LABELS mission_lang)

# The shipped missions validate against the in-tree plugins.
foreach(_m paper_single_point paper_single_point_baseline duct_survey plant_survey plant_scan_survey)
  add_test(NAME mission_lang.validate_${_m}
    COMMAND aerondt validate ${PROJECT_SOURCE_DIR}/missions/${_m}.xml)
  set_tests_properties(mission_lang.validate_${_m} PROPERTIES LABELS mission_lang)
endforeach()

# Simulated duct survey: needs the simulator, the controller and an NDT sensor
# plugin (loaded through the Host from the build tree).
if(TARGET aerondt_plugin_sim AND TARGET aerondt_plugin_contact_controller)
  add_executable(test_mission_duct_survey test_duct_survey.cpp)
  target_link_libraries(test_mission_duct_survey PRIVATE aerondt::framework GTest::gtest_main)
  target_compile_definitions(test_mission_duct_survey PRIVATE AERONDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  aerondt_warnings(test_mission_duct_survey)
  foreach(_p sim contact_controller ut_thickness)
    if(TARGET aerondt_plugin_${_p})
      add_dependencies(test_mission_duct_survey aerondt_plugin_${_p})
    endif()
  endforeach()
  gtest_discover_tests(test_mission_duct_survey DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS mission_lang TIMEOUT 120)
  add_executable(test_mission_plant_survey test_plant_survey.cpp)
  target_link_libraries(test_mission_plant_survey PRIVATE aerondt::framework GTest::gtest_main)
  target_compile_definitions(test_mission_plant_survey PRIVATE AERONDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  aerondt_warnings(test_mission_plant_survey)
  foreach(_p sim contact_controller ut_thickness octomap_ingest ompl_planner)
    if(TARGET aerondt_plugin_${_p})
      add_dependencies(test_mission_plant_survey aerondt_plugin_${_p})
    endif()
  endforeach()
  gtest_discover_tests(test_mission_plant_survey DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS mission_lang TIMEOUT 300)
  # Targets extracted from the plant's scan at mission start, flown in sorties.
  add_executable(test_mission_plant_scan_survey test_plant_scan_survey.cpp)
  target_link_libraries(test_mission_plant_scan_survey PRIVATE aerondt::framework GTest::gtest_main)
  target_compile_definitions(test_mission_plant_scan_survey PRIVATE AERONDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  aerondt_warnings(test_mission_plant_scan_survey)
  foreach(_p sim contact_controller ut_thickness octomap_ingest target_extractor ompl_planner)
    if(TARGET aerondt_plugin_${_p})
      add_dependencies(test_mission_plant_scan_survey aerondt_plugin_${_p})
    endif()
  endforeach()
  gtest_discover_tests(test_mission_plant_scan_survey DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS mission_lang TIMEOUT 300)
endif()
