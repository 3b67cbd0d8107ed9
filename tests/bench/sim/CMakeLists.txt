# bench_sim: real-time factor of the simulated vehicle (1 kHz, one core) and
# the cost of one A-scan. Not registered with CTest.
if(NOT TARGET aerondt::sim)
  return()
endif()
add_executable(bench_sim bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE aerondt::sim benchmark::benchmark)
aerondt_warnings(bench_sim)
