cmake_minimum_required(VERSION 3.25)
project(pushmog VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PUSHMOG_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PUSHMOG_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

find_package(nlohmann_json 3.11 REQUIRED)
find_package(CGAL REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib is a compiled library: always link through pkg-config so that its
# OpenSSL/zlib/brotli defines (which change class layouts) match.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_subdirectory(planner)
add_subdirectory(api)
add_subdirectory(server)
add_subdirectory(drivers)
add_subdirectory(sim)
add_subdirectory(clients)

if(PUSHMOG_BUILD_TESTS OR PUSHMOG_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
