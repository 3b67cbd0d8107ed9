foreach(_t test_force_observer test_admittance_filter test_contact_controller
           test_pivot_compensation test_gain_schedule test_pd_controller)
  add_executable(${_t} ${_t}.cpp)
  target_link_libraries(${_t} PRIVATE aerondt_contact_controller_static GTest::gtest_main)
  aerondt_warnings(${_t})
  gtest_discover_tests(${_t} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS controller)
endforeach()
