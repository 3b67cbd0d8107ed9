# VehicleRuntime, the built-in inspection steps and the metrics (label
# mission_runtime). Unit tests run against small recording fakes; the
# scenario tests fly the paper's experiment and its failure paths on the
# simulator with the real contact controller, one executable per scenario,
# each with a time limit.
set(_rt_out ${CMAKE_CURRENT_BINARY_DIR}/out)

file(GLOB _rt_unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_unit_*.cpp)
add_executable(test_mission_runtime_unit ${_rt_unit_sources})
target_link_libraries(test_mission_runtime_unit PRIVATE aerondt::framework GTest::gtest_main
  nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(test_mission_runtime_unit PRIVATE
  ${PROJECT_SOURCE_DIR}/framework/src/mission/runtime ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_mission_runtime_unit PRIVATE AERONDT_TEST_OUT_DIR="${_rt_out}")
aerondt_warnings(test_mission_runtime_unit)
gtest_discover_tests(test_mission_runtime_unit DISCOVERY_TIMEOUT 120
  PROPERTIES LABELS mission_runtime TIMEOUT 60)

if(TARGET aerondt_sim AND TARGET aerondt_contact_controller_static)
  add_library(mission_runtime_scenario STATIC support/scenario.cpp)
  target_link_libraries(mission_runtime_scenario PUBLIC aerondt::framework aerondt_sim
    aerondt_contact_controller_static)
  target_include_directories(mission_runtime_scenario PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(mission_runtime_scenario PRIVATE AERONDT_TEST_OUT_DIR="${_rt_out}")
  if(TARGET aerondt_ut_thickness_static)
    target_link_libraries(mission_runtime_scenario PUBLIC aerondt_ut_thickness_static)
    target_compile_definitions(mission_runtime_scenario PRIVATE AERONDT_HAVE_UT_THICKNESS)
  endif()
  aerondt_warnings(mission_runtime_scenario)

  # One executable per scenario; the limit is a hang guard (each runs in ~1 s).
  file(GLOB _rt_scenarios CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_scenario_*.cpp)
  foreach(_f ${_rt_scenarios})
    get_filename_component(_s ${_f} NAME_WE)
    string(REPLACE "test_scenario_" "" _s ${_s})
    add_executable(test_scenario_${_s} ${_f})
    target_link_libraries(test_scenario_${_s} PRIVATE mission_runtime_scenario GTest::gtest_main
      nlohmann_json::nlohmann_json)
    aerondt_warnings(test_scenario_${_s})
    gtest_discover_tests(test_scenario_${_s} DISCOVERY_TIMEOUT 120
      PROPERTIES LABELS mission_runtime TIMEOUT 60)
  endforeach()

  # Manual driver for tuning and the report figures (not a test).
  add_executable(mission_runtime_run_scenario tools/run_scenario.cpp)
  target_link_libraries(mission_runtime_run_scenario PRIVATE mission_runtime_scenario)
  aerondt_warnings(mission_runtime_run_scenario)
endif()
