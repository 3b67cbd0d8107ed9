# bench_map: fast OctoMap insertion vs octomap's insertPointCloud, stock and
# best mode, with speed ratios and map agreement as counters (not in CTest).
#   bench_map [--benchmark_filter=room]   (AERONDT_BENCH_SCAN=big.pcd: use that
#   scan as the 1M-point case instead of the synthetic one)
if(NOT TARGET aerondt_octomap_ingest_static)
  return()
endif()
add_executable(bench_map bench_map.cpp)
target_include_directories(bench_map PRIVATE
  ${CMAKE_SOURCE_DIR}/plugins/octomap_ingest ${CMAKE_SOURCE_DIR}/tests/plugins/octomap_ingest)
target_link_libraries(bench_map PRIVATE aerondt_octomap_ingest_static benchmark::benchmark aerondt_test_support)
aerondt_warnings(bench_map)
