# Benchmarks (Google Benchmark). Built with AERONDT_BUILD_BENCHMARKS, never run
# by CTest: performance figures are ratios against a baseline in the same run.
if(NOT AERONDT_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)
file(GLOB _bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _bench_dirs)
foreach(_d ${_bench_dirs})
  if(IS_DIRECTORY ${_d} AND EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()
