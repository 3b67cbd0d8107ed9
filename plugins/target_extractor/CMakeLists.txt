# TargetExtractor "surface_targets" (PCL for surfaces, OpenCV aruco for
# markers, the framework's CollisionChecker for standoff/corridor checks).
find_package(PCL 1.10 QUIET REQUIRED COMPONENTS common kdtree search features sample_consensus segmentation)
find_package(OpenCV 4 QUIET REQUIRED COMPONENTS core imgproc imgcodecs calib3d aruco)

add_library(aerondt_target_extractor_deps INTERFACE)
target_include_directories(aerondt_target_extractor_deps SYSTEM INTERFACE
  ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(aerondt_target_extractor_deps INTERFACE
  ${PCL_LIBRARIES} ${OpenCV_LIBS} ${OCTOMAP_LIBRARIES} nlohmann_json::nlohmann_json)
target_compile_definitions(aerondt_target_extractor_deps INTERFACE ${PCL_DEFINITIONS})
# Switch for the standoff/corridor backend: aerondt::CollisionChecker (FCL)
# when the framework provides it, else the plugin's own OctoMap voxel walk.
if(EXISTS ${PROJECT_SOURCE_DIR}/framework/src/map/collision_checker.cpp)
  target_compile_definitions(aerondt_target_extractor_deps INTERFACE AERONDT_TARGETS_HAVE_COLLISION_CHECKER)
endif()

aerondt_add_plugin(target_extractor
  ENTRY plugin.cpp
  SOURCES extractor.cpp surface_analysis.cpp free_space.cpp cml_csv.cpp aruco_markers.cpp
  LIBS aerondt_target_extractor_deps)
