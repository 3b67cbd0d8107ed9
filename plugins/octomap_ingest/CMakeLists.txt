# MapSource "octomap_ingest": PCD/PLY (PCL) or .bt/.ot -> cleaned cloud + OctoMap.
# PCL headers are included only by cloud_io.cpp and outlier_filter.cpp.
find_package(PCL 1.10 REQUIRED COMPONENTS common io filters kdtree search)

add_library(aerondt_octomap_ingest_deps INTERFACE)
target_include_directories(aerondt_octomap_ingest_deps SYSTEM INTERFACE
  ${PCL_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(aerondt_octomap_ingest_deps INTERFACE
  ${PCL_LIBRARIES} ${OCTOMAP_LIBRARIES} Threads::Threads)

aerondt_add_plugin(octomap_ingest
  ENTRY plugin.cpp
  SOURCES
    octomap_ingest.cpp
    cloud_io.cpp
    pcd_header.cpp
    cleaning.cpp
    outlier_filter.cpp
    fast_insertion.cpp
    octree_io.cpp
    map_compare.cpp
  LIBS aerondt_octomap_ingest_deps)
