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

# report.html (`aerondt run`, `aerondt report`; tools/aerondt/report_html/):
# a static library, so that tests/report links the same code. Its page
# template is embedded at build time (embed.cmake), so the executable needs
# no data file; three.js and chart.js are read from Debian's
# /usr/share/javascript when a report is written.
set(_report_tpl ${CMAKE_CURRENT_SOURCE_DIR}/aerondt/report_html/template.html)
set(_report_tpl_cpp ${CMAKE_CURRENT_BINARY_DIR}/report_html_template.cpp)
add_custom_command(OUTPUT ${_report_tpl_cpp}
  COMMAND ${CMAKE_COMMAND} -DIN=${_report_tpl} -DOUT=${_report_tpl_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/aerondt/report_html/embed.cmake
  DEPENDS ${_report_tpl} ${CMAKE_CURRENT_SOURCE_DIR}/aerondt/report_html/embed.cmake
  COMMENT "Embedding the report.html template")
file(GLOB AERONDT_REPORT_HTML_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/aerondt/report_html/*.cpp)
add_library(aerondt_report_html STATIC ${AERONDT_REPORT_HTML_SOURCES} ${_report_tpl_cpp})
target_include_directories(aerondt_report_html PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/aerondt)
target_link_libraries(aerondt_report_html PUBLIC aerondt::framework nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
# A compressed flight log (flight.csv.gz) is read when zlib is there.
find_package(ZLIB QUIET)
if(ZLIB_FOUND)
  target_link_libraries(aerondt_report_html PRIVATE ZLIB::ZLIB)
  target_compile_definitions(aerondt_report_html PRIVATE AERONDT_REPORT_HTML_ZLIB=1)
endif()
aerondt_warnings(aerondt_report_html)
target_link_libraries(aerondt PRIVATE aerondt_report_html)
