# Tests of the target_extractor plugin (label perception).
find_package(PCL 1.10 QUIET REQUIRED COMPONENTS common io)
find_package(OpenCV 4 QUIET REQUIRED COMPONENTS core imgproc imgcodecs aruco)
add_executable(test_target_extractor
  synthetic_scene.cpp
  test_surface_targets.cpp
  test_cml.cpp
  test_aruco.cpp
  test_bad_side_files.cpp
  test_real_scans.cpp
  test_real_clouds.cpp
  test_sim_worlds.cpp)
target_include_directories(test_target_extractor SYSTEM PRIVATE
  ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_include_directories(test_target_extractor PRIVATE ${PROJECT_SOURCE_DIR}/plugins/octomap_ingest)
target_link_libraries(test_target_extractor PRIVATE aerondt_target_extractor_static aerondt_octomap_ingest_static
  ${PCL_IO_LIBRARIES} ${PCL_COMMON_LIBRARIES} ${OpenCV_LIBS} ${OCTOMAP_LIBRARIES}
  nlohmann_json::nlohmann_json tinyxml2::tinyxml2 GTest::gtest_main aerondt_test_support)
target_compile_definitions(test_target_extractor PRIVATE
  AERONDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
aerondt_warnings(test_target_extractor)
gtest_discover_tests(test_target_extractor DISCOVERY_TIMEOUT 120 PROPERTIES LABELS perception)
