# ApproachPlanner "ompl": OMPL search + the framework's CollisionChecker (FCL)
# + minimum-snap smoothing. OMPL headers are included only by search.cpp.
find_package(ompl REQUIRED)

add_library(aerondt_ompl_planner_deps INTERFACE)
target_include_directories(aerondt_ompl_planner_deps SYSTEM INTERFACE
  ${OMPL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(aerondt_ompl_planner_deps INTERFACE ${OMPL_LIBRARIES} ${OCTOMAP_LIBRARIES})

aerondt_add_plugin(ompl_planner
  ENTRY plugin.cpp
  SOURCES approach_planner.cpp search.cpp smooth.cpp reachability.cpp lattice_search.cpp
          escape.cpp
  LIBS aerondt_ompl_planner_deps)
# Tests and benchmarks reach the module classes directly.
if(TARGET aerondt_ompl_planner_static)
  target_include_directories(aerondt_ompl_planner_static PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
endif()
