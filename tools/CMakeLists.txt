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
# The plot script an installed `aerondt run` calls (share/aerondt, found
# relative to the executable; see findPlotScript in aerondt/cmd_run.cpp).
install(FILES plot_experiment.py DESTINATION ${CMAKE_INSTALL_DATADIR}/aerondt)

# The robustness campaign (`aerondt campaign`, tools/aerondt/campaign/): a
# static library, so that tests/campaign links the same code.
file(GLOB AERONDT_CAMPAIGN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aerondt/campaign/*.cpp)
add_library(aerondt_campaign STATIC ${AERONDT_CAMPAIGN_SOURCES})
target_include_directories(aerondt_campaign PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/aerondt)
target_link_libraries(aerondt_campaign PUBLIC aerondt::framework aerondt::sim nlohmann_json::nlohmann_json
  PRIVATE tinyxml2::tinyxml2 fmt::fmt)
aerondt_warnings(aerondt_campaign)
target_link_libraries(aerondt PRIVATE aerondt_campaign)
install(FILES plot_campaign.py DESTINATION ${CMAKE_INSTALL_DATADIR}/aerondt)
