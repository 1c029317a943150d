cmake_minimum_required(VERSION 3.25)
project(stobench VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the numbers in results/ come from an optimized, portable build
# (no -march=native, no -ffast-math: FMA contraction would change the published numbers).
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STOBENCH_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(STOBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STOBENCH_BUILD_BENCHMARKS "Build the Google Benchmark timings" ON)
option(STOBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (at -O1)" OFF)
option(STOBENCH_FUZZ "Also build the libFuzzer targets in tests/fuzz (needs clang; implies STOBENCH_SANITIZE)" OFF)
option(STOBENCH_PCH "Precompile the heavy third-party headers once for every target" ON)
option(STOBENCH_CCACHE "Compile through ccache when it is installed" ON)

if(STOBENCH_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(STOBENCH_CCACHE_PROGRAM ccache)
  if(STOBENCH_CCACHE_PROGRAM)
    # The sloppiness lets ccache cache the compiles that use the precompiled header; the base
    # directory makes paths relative, so two checkouts (git worktrees) share the cache.
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
        CCACHE_SLOPPINESS=pch_defines,time_macros CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} ${STOBENCH_CCACHE_PROGRAM})
  endif()
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
if(STOBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(STOBENCH_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# Warnings and language level for every stobench target, without touching global flags.
add_library(stobench_options INTERFACE)
target_compile_features(stobench_options INTERFACE cxx_std_20)
target_compile_options(stobench_options INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${STOBENCH_WERROR}>:-Werror>
                       -ffp-contract=off)
target_include_directories(stobench_options INTERFACE ${PROJECT_SOURCE_DIR})
if(STOBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STOBENCH_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(STOBENCH_SANITIZE ON)
endif()
if(STOBENCH_SANITIZE)
  # -O1 and line tables only: the sanitizers' reports keep file and line, and the build costs a
  # fraction of -O2 -g (these flags come after the build type's, so they win).
  set(sanitizers address,undefined)
  target_compile_options(stobench_options INTERFACE -fsanitize=${sanitizers} -fno-sanitize-recover=all
                         -fno-omit-frame-pointer -O1 $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  target_link_options(stobench_options INTERFACE -fsanitize=${sanitizers})
endif()
if(STOBENCH_FUZZ)
  # One build serves the sanitizer suite and the fuzzers: every library carries the fuzzers'
  # coverage instrumentation (the sanitizer runtime stubs it out in the test binaries).
  target_compile_options(stobench_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

# The heavy third-party headers, precompiled once and reused by every target (REUSE_FROM needs
# the same flags and definitions everywhere: no target adds a definition of its own).
set(STOBENCH_PCH_HEADERS <Eigen/Core> <Eigen/Cholesky> <Eigen/LU> <nlohmann/json.hpp> <ceres/jet.h> <algorithm>
    <cmath> <filesystem> <map> <optional> <string> <variant> <vector>)
if(STOBENCH_PCH)
  add_library(stobench_pch OBJECT cmake/pch.cc)
  target_link_libraries(stobench_pch PRIVATE stobench_options Eigen3::Eigen nlohmann_json::nlohmann_json Ceres::ceres)
  target_precompile_headers(stobench_pch PRIVATE ${STOBENCH_PCH_HEADERS})
endif()
# stobench_use_pch(FROM pch_target target...): compile the targets with pch_target's header.
function(stobench_use_pch)
  cmake_parse_arguments(ARG "" "FROM" "" ${ARGN})
  if(STOBENCH_PCH)
    foreach(target IN LISTS ARG_UNPARSED_ARGUMENTS)
      target_precompile_headers(${target} REUSE_FROM ${ARG_FROM})
    endforeach()
  endif()
endfunction()

add_subdirectory(estimators)
add_subdirectory(plants)
add_subdirectory(identification)
add_subdirectory(bench)
if(STOBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(STOBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

message(STATUS "stobench: build type ${CMAKE_BUILD_TYPE}, werror=${STOBENCH_WERROR}, "
               "tests=${STOBENCH_BUILD_TESTS}, benchmarks=${STOBENCH_BUILD_BENCHMARKS}, "
               "sanitize=${STOBENCH_SANITIZE}, fuzz=${STOBENCH_FUZZ}")
