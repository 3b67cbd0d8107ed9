# aerondt_add_plugin(<name> ENTRY <file-with-AERONDT_PLUGIN> [SOURCES ...] [LIBS ...]
#                    [NO_INSTALL])
#
# Builds lib/aerondt/plugins/libaerondt_plugin_<name>.so (a MODULE, loaded by
# the host with dlopen) and, for tests, the static library
# aerondt_<name>_static whose descriptor function is
# aerondt_plugin_descriptor_<ident>() (no exported entry point).
# Works in-tree and from an installed SDK (find_package(aerondt)).
function(aerondt_add_plugin name)
  cmake_parse_arguments(P "NO_INSTALL" "ENTRY" "SOURCES;LIBS" ${ARGN})
  if(NOT P_ENTRY)
    message(FATAL_ERROR "aerondt_add_plugin(${name}): ENTRY is required")
  endif()
  if(TARGET aerondt::framework)
    set(_sdk aerondt::framework)
  else()
    set(_sdk aerondt_framework)
  endif()
  set(_objs)
  if(P_SOURCES)
    add_library(aerondt_${name}_obj OBJECT ${P_SOURCES})
    target_link_libraries(aerondt_${name}_obj PUBLIC ${_sdk} ${P_LIBS})
    # Hidden like the module itself: the only symbol a plugin exports is its entry point.
    set_target_properties(aerondt_${name}_obj PROPERTIES POSITION_INDEPENDENT_CODE ON
      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
    if(COMMAND aerondt_warnings)
      aerondt_warnings(aerondt_${name}_obj)
    endif()
    set(_objs $<TARGET_OBJECTS:aerondt_${name}_obj>)
  endif()

  add_library(aerondt_plugin_${name} MODULE ${P_ENTRY} ${_objs})
  target_compile_definitions(aerondt_plugin_${name} PRIVATE AERONDT_PLUGIN_SHARED)
  target_link_libraries(aerondt_plugin_${name} PRIVATE ${_sdk} ${P_LIBS})
  set_target_properties(aerondt_plugin_${name} PROPERTIES
    PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED AERONDT_PLUGIN_BUILD_DIR)
    set_target_properties(aerondt_plugin_${name} PROPERTIES
      LIBRARY_OUTPUT_DIRECTORY ${AERONDT_PLUGIN_BUILD_DIR})
  endif()
  if(COMMAND aerondt_warnings)
    aerondt_warnings(aerondt_plugin_${name})
  endif()

  if(AERONDT_BUILD_TESTS OR AERONDT_PLUGIN_STATIC)
    add_library(aerondt_${name}_static STATIC ${P_ENTRY} ${_objs})
    target_link_libraries(aerondt_${name}_static PUBLIC ${_sdk} ${P_LIBS})
    if(COMMAND aerondt_warnings)
      aerondt_warnings(aerondt_${name}_static)
    endif()
  endif()
  if(DEFINED AERONDT_PLUGIN_INSTALL_DIR AND NOT P_NO_INSTALL)
    install(TARGETS aerondt_plugin_${name} LIBRARY DESTINATION ${AERONDT_PLUGIN_INSTALL_DIR}
      COMPONENT plugins)
  endif()
endfunction()
