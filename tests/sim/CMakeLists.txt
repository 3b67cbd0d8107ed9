# Simulator tests (label sim): physics against theory, contact, magnet,
# A-scans, world validation, LiDAR/camera determinism, the sim plugin.
if(NOT TARGET aerondt::sim)
  return()
endif()
find_package(OpenCV REQUIRED COMPONENTS core aruco)
file(GLOB _sim_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_sim ${_sim_tests})
target_link_libraries(test_sim PRIVATE aerondt::sim aerondt_sim_static GTest::gtest_main ${OpenCV_LIBS})
target_include_directories(test_sim SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})  # test_camera.cpp only
target_compile_definitions(test_sim PRIVATE AERONDT_SIM_TEST_WORLDS="${CMAKE_SOURCE_DIR}/sim/worlds")
aerondt_warnings(test_sim)
gtest_discover_tests(test_sim DISCOVERY_TIMEOUT 120 PROPERTIES LABELS sim)
