# Software faults and kill -9 (label faults), end to end through `aerondt
# run` (issue 13): an exception from the NDT sensor or the controller in
# contact, the flight log and the event log on a full disk, the report
# unwritable after a target, SIGTERM/SIGHUP in contact, and kill -9 at 20
# seeded instants of a survey, each resumed. Each run is judged from
# truth.csv, report.json/report.csv and its exit code. The faulty
# components are a plugin built here (fault_plugin.cpp), never installed.
if(NOT TARGET aerondt_campaign OR NOT TARGET aerondt_plugin_sim OR NOT TARGET aerondt_plugin_ut_thickness
   OR NOT TARGET aerondt_plugin_contact_controller)
  return()
endif()

set(_fault_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
add_library(aerondt_fault_fixture MODULE fault_plugin.cpp)
target_link_libraries(aerondt_fault_fixture PRIVATE aerondt::framework)
target_compile_definitions(aerondt_fault_fixture PRIVATE AERONDT_PLUGIN_SHARED)
set_target_properties(aerondt_fault_fixture PROPERTIES
  OUTPUT_NAME aerondt_plugin_fault_fixture PREFIX "lib"
  LIBRARY_OUTPUT_DIRECTORY ${_fault_plugin_dir}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
aerondt_warnings(aerondt_fault_fixture)

add_executable(test_faults test_software_faults.cpp test_signals_in_contact.cpp test_kill9_resume.cpp)
target_link_libraries(test_faults PRIVATE aerondt_campaign GTest::gtest_main)
target_include_directories(test_faults PRIVATE ${PROJECT_SOURCE_DIR}/tests/campaign)
target_compile_definitions(test_faults PRIVATE
  AERONDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AERONDT_EXE="$<TARGET_FILE:aerondt>"
  AERONDT_TEST_OUT="${CMAKE_CURRENT_BINARY_DIR}/out"
  AERONDT_FAULT_PLUGIN_DIR="${_fault_plugin_dir}")
aerondt_warnings(test_faults)
add_dependencies(test_faults aerondt aerondt_fault_fixture aerondt_plugin_sim
  aerondt_plugin_contact_controller aerondt_plugin_ut_thickness)
foreach(_p octomap_ingest ompl_planner)
  if(TARGET aerondt_plugin_${_p})
    add_dependencies(test_faults aerondt_plugin_${_p})
  endif()
endforeach()
gtest_discover_tests(test_faults DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS faults TIMEOUT 120)
