cmake_minimum_required(VERSION 3.20)
project(hexquant VERSION 0.1.0 LANGUAGES CXX)

# Options default ON only when hexquant is the top-level project.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" HEXQUANT_TOPLEVEL)
option(HEXQUANT_BUILD_TESTS "Build the test suite" ${HEXQUANT_TOPLEVEL})
option(HEXQUANT_BUILD_BENCH "Build the benchmarks" ${HEXQUANT_TOPLEVEL})
option(HEXQUANT_WERROR "Treat warnings in project code as errors" ON)
option(HEXQUANT_ASAN "Build with AddressSanitizer + UBSan (use with CMAKE_BUILD_TYPE=Debug)" OFF)
option(HEXQUANT_LIBFUZZER
  "Build the libFuzzer target fuzz_hexex_reader (clang only; instruments the project code)" OFF)
if(HEXQUANT_LIBFUZZER AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HEXQUANT_LIBFUZZER needs clang: -DCMAKE_CXX_COMPILER=clang++")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

include(cmake/Dependencies.cmake)
include(cmake/Stage.cmake)

add_subdirectory(src)
add_subdirectory(apps/hexquant)

if(HEXQUANT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HEXQUANT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
