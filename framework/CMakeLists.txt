# The SDK (public headers) and host runtime. Sources are globbed so that each
# area (plugin/, runtime/, log/, mission/, trajectory/, planning/) can grow
# without edits here.
find_package(fcl REQUIRED)  # CollisionChecker (src/map/collision_checker.cpp)
find_package(ZLIB REQUIRED) # the flight log compressed as written (src/log/flight_log.cpp), read back (metrics)
file(GLOB_RECURSE AERONDT_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(aerondt_framework SHARED ${AERONDT_FRAMEWORK_SOURCES})
add_library(aerondt::framework ALIAS aerondt_framework)
set_target_properties(aerondt_framework PROPERTIES EXPORT_NAME framework
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(aerondt_framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(aerondt_framework PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(aerondt_framework SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_features(aerondt_framework PUBLIC cxx_std_20)
target_compile_definitions(aerondt_framework PUBLIC
  AERONDT_SDK_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(aerondt_framework
  PUBLIC Eigen3::Eigen
  PRIVATE tinyxml2::tinyxml2 nlohmann_json::nlohmann_json fmt::fmt ${OCTOMAP_LIBRARIES} fcl
          ${CMAKE_DL_LIBS} Threads::Threads ZLIB::ZLIB)
aerondt_warnings(aerondt_framework)

install(TARGETS aerondt_framework EXPORT aerondtTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/aerondt DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
