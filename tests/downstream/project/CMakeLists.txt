# A plugin built outside the aerondt tree, against an installed SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<aerondt prefix> && cmake --build build
#   <prefix>/bin/aerondt plugins --path build
cmake_minimum_required(VERSION 3.22)
project(aerondt_downstream_example VERSION 1.0.0 LANGUAGES CXX)

find_package(aerondt 0.1 REQUIRED)
message(STATUS "aerondt ${aerondt_VERSION}; plugins of the SDK in ${aerondt_PLUGIN_DIR}")

aerondt_add_plugin(downstream_example ENTRY src/plugin.cpp SOURCES src/echo_gap_sensor.cpp)
