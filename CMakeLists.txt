cmake_minimum_required(VERSION 3.25)
project(unilips VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(UNILIPS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(UNILIPS_BUILD_BENCH "Build the Google Benchmark programs" ON)

include(cmake/Dependencies.cmake)
include(cmake/UnilipsModule.cmake)

add_subdirectory(src/unilips)
add_subdirectory(apps/unilips)

if(UNILIPS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UNILIPS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
