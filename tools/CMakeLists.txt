# The `aerondt` command. Each subcommand lives in its own cmd_*.cpp and
# registers itself (see tools/aerondt/subcommand.hpp); heavy libraries (PCL,
# OMPL) are reached through plugins, never linked here.
file(GLOB AERONDT_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aerondt/*.cpp)
add_executable(aerondt ${AERONDT_CLI_SOURCES})
target_include_directories(aerondt PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/aerondt)
target_link_libraries(aerondt PRIVATE aerondt::framework CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json)
if(TARGET aerondt::sim)
  target_link_libraries(aerondt PRIVATE aerondt::sim)
endif()
aerondt_warnings(aerondt)
install(TARGETS aerondt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
