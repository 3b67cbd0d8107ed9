# The real point clouds (shared/data/real beside the clone). Tests that read
# them skip without them, naming the folder, and fail when CI=true
# (tests/support/real_data.hpp).
set(AERONDT_REAL_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data/real" CACHE PATH
  "folder of the real point clouds read by some tests and benchmarks")
add_library(aerondt_test_support INTERFACE)
target_include_directories(aerondt_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(aerondt_test_support INTERFACE
  AERONDT_REAL_DATA_DIR="${AERONDT_REAL_DATA_DIR}")

# Every folder with a CMakeLists.txt is one test area (framework, sim, plugins/<name>, mission, bench, downstream).
file(GLOB _plugin_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _plugin_dirs)
foreach(_d ${_plugin_dirs})
  if(IS_DIRECTORY ${_d} AND EXISTS ${_d}/CMakeLists.txt)
    add_subdirectory(${_d})
  endif()
endforeach()
