# libFuzzer targets, built only with -DAERONDT_BUILD_FUZZERS=ON and clang:
#   cmake -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DAERONDT_BUILD_FUZZERS=ON
#   cmake --build build-fuzz --target fuzz_mission_parser
#   build-fuzz/bin/fuzz_mission_parser -max_total_time=60 tests/fuzz/corpus/mission
if(NOT AERONDT_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "AERONDT_BUILD_FUZZERS needs clang (libFuzzer); fuzz targets skipped")
  return()
endif()
add_executable(fuzz_mission_parser fuzz_mission_parser.cpp)
target_link_libraries(fuzz_mission_parser PRIVATE aerondt::framework)
target_compile_options(fuzz_mission_parser PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_mission_parser PRIVATE -fsanitize=fuzzer,address,undefined)
aerondt_warnings(fuzz_mission_parser)
# A short smoke run over the seed corpus, so the target is exercised in CI.
add_test(NAME fuzz.mission_parser_smoke
  COMMAND fuzz_mission_parser -runs=2000 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/mission)
set_tests_properties(fuzz.mission_parser_smoke PROPERTIES LABELS "mission_lang;fuzz")
