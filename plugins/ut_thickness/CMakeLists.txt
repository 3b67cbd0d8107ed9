# NdtSensor "ut_multi_echo": thickness from raw A-scans by multiple-echo timing.
aerondt_add_plugin(ut_thickness ENTRY plugin.cpp
  SOURCES echo_analysis.cpp stability_filter.cpp ut_multi_echo.cpp)
if(TARGET aerondt_ut_thickness_static)
  target_include_directories(aerondt_ut_thickness_static PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
endif()
