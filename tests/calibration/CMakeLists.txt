add_executable(test_thrust_calibration test_thrust_calibration.cpp)
target_link_libraries(test_thrust_calibration PRIVATE aerondt::framework GTest::gtest_main)
aerondt_warnings(test_thrust_calibration)
gtest_discover_tests(test_thrust_calibration DISCOVERY_TIMEOUT 120 PROPERTIES LABELS controller)

# End to end: the tool flies the 0..400 g hovers on the simulator through the
# plugin host and must recover the simulator's c_f within 1% (exit code 3
# otherwise). Needs the sim and contact_controller plugins built.
if(TARGET aerondt AND TARGET aerondt_plugin_sim AND TARGET aerondt_plugin_contact_controller)
  add_test(NAME calibrate_thrust.simulate_recovers_cf
    COMMAND $<TARGET_FILE:aerondt> calibrate-thrust --simulate --seed 3
            --out ${CMAKE_CURRENT_BINARY_DIR}/calibrate_thrust_sim --max-rel-error 0.01)
  set_tests_properties(calibrate_thrust.simulate_recovers_cf PROPERTIES
    LABELS controller TIMEOUT 60
    ENVIRONMENT "AERONDT_PLUGIN_PATH=${AERONDT_PLUGIN_BUILD_DIR}"
    PASS_REGULAR_EXPRESSION "relative error [-+]0\\.[0-9]+%")
  add_test(NAME calibrate_thrust.bad_log_is_an_error
    COMMAND $<TARGET_FILE:aerondt> calibrate-thrust ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
  set_tests_properties(calibrate_thrust.bad_log_is_an_error PROPERTIES
    LABELS controller TIMEOUT 30 PASS_REGULAR_EXPRESSION "missing column 't_s'")
endif()
