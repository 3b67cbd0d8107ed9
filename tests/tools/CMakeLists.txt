# Tests of the setup scripts (label tools). They change nothing on the
# machine: fake dpkg-query, apt-get, sudo and id come first on PATH.
add_test(NAME tools.setup_deps_fake_apt
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_setup_deps.sh
          ${PROJECT_SOURCE_DIR}/tools/setup-deps ${CMAKE_CURRENT_BINARY_DIR}/setup_deps)
set_tests_properties(tools.setup_deps_fake_apt PROPERTIES LABELS tools TIMEOUT 60)
