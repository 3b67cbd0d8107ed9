# Planning area: collision checking, survey ordering (framework, no OMPL).
file(GLOB _planning_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_planning ${_planning_tests})
target_include_directories(test_planning SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(test_planning PRIVATE aerondt::framework ${OCTOMAP_LIBRARIES} GTest::gtest_main)
aerondt_warnings(test_planning)
gtest_discover_tests(test_planning DISCOVERY_TIMEOUT 120 PROPERTIES LABELS planning)
