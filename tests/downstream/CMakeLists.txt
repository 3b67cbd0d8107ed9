# Downstream check (label: downstream): install this build into a temporary
# prefix, build tests/downstream/project against it with find_package(aerondt),
# and check that the INSTALLED `aerondt plugins` loads the plugin it built.
add_test(NAME downstream.install_build_load
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DPROJECT_DIR=${CMAKE_CURRENT_SOURCE_DIR}/project
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER}
    -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_downstream.cmake)
set_tests_properties(downstream.install_build_load PROPERTIES
  LABELS downstream TIMEOUT 300 RUN_SERIAL ON)
