# bench_campaign: where one campaign run's time goes (issue 12, item 7):
# process start-up and plugin loading, the flight itself (physics, control,
# NDT), and its logs. Not registered with CTest.
if(NOT TARGET aerondt_campaign OR NOT TARGET aerondt_plugin_sim)
  return()
endif()
add_executable(bench_campaign bench_campaign.cpp)
target_link_libraries(bench_campaign PRIVATE aerondt_campaign benchmark::benchmark)
target_compile_definitions(bench_campaign PRIVATE
  AERONDT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  AERONDT_EXE="$<TARGET_FILE:aerondt>"
  AERONDT_PLUGIN_DIR="${AERONDT_PLUGIN_BUILD_DIR}")
add_dependencies(bench_campaign aerondt)
foreach(_p sim contact_controller ut_thickness)
  add_dependencies(bench_campaign aerondt_plugin_${_p})
endforeach()
aerondt_warnings(bench_campaign)
