# bench_planner: approach planner and survey ordering figures (not in CTest).
add_executable(bench_planner bench_planner.cpp plant_map.cpp)
target_include_directories(bench_planner SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(bench_planner PRIVATE AERONDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_planner PRIVATE aerondt_ompl_planner_static ${OCTOMAP_LIBRARIES}
  benchmark::benchmark)
aerondt_warnings(bench_planner)
