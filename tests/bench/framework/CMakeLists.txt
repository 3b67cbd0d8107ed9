# bench_framework: FlightLog rows against an fprintf baseline, and the
# executor's per-tick overhead (not in CTest).
add_executable(bench_framework bench_framework.cpp)
target_link_libraries(bench_framework PRIVATE aerondt::framework benchmark::benchmark)
aerondt_warnings(bench_framework)
