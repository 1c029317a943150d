# 3.22: the CMake of Ubuntu 22.04 (ROS 2 Humble), where a controller that links the library builds.
cmake_minimum_required(VERSION 3.22)
project(stobench VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Velocity observers for mechanical systems with friction, and their benchmark")

# Release by default: the numbers in results/ come from an optimized, portable build
# (no -march=native, no -ffast-math: FMA contraction would change the published numbers).
# As a subproject, the consumer's build type is left alone.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# As a subproject (add_subdirectory, FetchContent) only the library is built: stobench::observers
# (Eigen) and stobench::plants (Eigen, nlohmann-json). The benchmark, its tests and timings need
# Ceres, CLI11, GoogleTest and Google Benchmark besides.
option(STOBENCH_BUILD_BENCH "Build the benchmark: runner, command line, identification" ${PROJECT_IS_TOP_LEVEL})
option(STOBENCH_BUILD_TESTS "Build the GoogleTest suite (needs STOBENCH_BUILD_BENCH)" ${PROJECT_IS_TOP_LEVEL})
option(STOBENCH_BUILD_BENCHMARKS "Build the Google Benchmark timings (needs STOBENCH_BUILD_BENCH)"
       ${PROJECT_IS_TOP_LEVEL})
option(STOBENCH_INSTALL "Generate the install rules and the Debian package of the library" ${PROJECT_IS_TOP_LEVEL})
option(STOBENCH_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(STOBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (at -O1)" OFF)
option(STOBENCH_FUZZ "Also build the libFuzzer targets in tests/fuzz (needs clang; implies STOBENCH_SANITIZE)" OFF)
option(STOBENCH_PCH "Precompile the heavy third-party headers once for every target" ON)
option(STOBENCH_CCACHE "Compile through ccache when it is installed" ON)
option(STOBENCH_UNITY "Compile each of our targets' sources as one translation unit (CMake's unity build)"
       ${PROJECT_IS_TOP_LEVEL})

if(STOBENCH_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(STOBENCH_CCACHE_PROGRAM ccache)
  if(STOBENCH_CCACHE_PROGRAM)
    # The sloppiness lets ccache cache the compiles that use the precompiled header; the base
    # directory makes paths relative, so two checkouts (git worktrees) share the cache.
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env
        CCACHE_SLOPPINESS=pch_defines,time_macros CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} ${STOBENCH_CCACHE_PROGRAM})
  endif()
endif()

if((STOBENCH_BUILD_TESTS OR STOBENCH_BUILD_BENCHMARKS) AND NOT STOBENCH_BUILD_BENCH)
  message(FATAL_ERROR "STOBENCH_BUILD_TESTS and STOBENCH_BUILD_BENCHMARKS need STOBENCH_BUILD_BENCH=ON")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
if(STOBENCH_BUILD_BENCH)
  find_package(Ceres REQUIRED)
  find_package(CLI11 REQUIRED)
endif()
if(STOBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
if(STOBENCH_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

# Warnings, FP contraction off and the language level for stobench's own targets, without touching
# global flags; the library targets use it privately (BUILD_INTERFACE), so a consumer gets none of it.
# -fno-math-errno: std::sqrt becomes the sqrtsd instruction alone, without the branch to the C
# library that sets errno on a negative argument (no errno of a math function is read here); the
# value is the same, the square root being correctly rounded either way.
add_library(stobench_options INTERFACE)
target_compile_features(stobench_options INTERFACE cxx_std_20)
target_compile_options(stobench_options INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${STOBENCH_WERROR}>:-Werror>
                       -ffp-contract=off -fno-math-errno)
target_include_directories(stobench_options INTERFACE ${PROJECT_SOURCE_DIR})
# Our executables link with lld where it is installed (Debian lld; scripts/install_deps.sh installs
# it): a test binary under the sanitizers links in 1.0 s of CPU with it and 3.1 s with GNU ld, and
# the suite is some fifty binaries. The linker changes no number the binaries compute. Only when
# stobench is the top-level project: the static library's link options would reach the link line
# of a consumer that adds stobench with add_subdirectory.
if(PROJECT_IS_TOP_LEVEL)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=lld STOBENCH_HAVE_LLD)
  if(STOBENCH_HAVE_LLD)
    target_link_options(stobench_options INTERFACE -fuse-ld=lld)
  endif()
endif()

# The library's headers are included as "stobench/estimators/...", "stobench/plants/...", the
# paths they are installed under: the build tree gets the same include root, as links to the
# source folders, so one spelling compiles here and against an installed copy.
set(STOBENCH_BUILD_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${STOBENCH_BUILD_INCLUDE_DIR}/stobench)
foreach(room IN ITEMS estimators plants)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${room} ${STOBENCH_BUILD_INCLUDE_DIR}/stobench/${room} SYMBOLIC)
endforeach()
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
  # One build serves the sanitizer suite and the fuzzers: the fuzzers' coverage instrumentation
  # goes only into the sources they feed (tests/fuzz/coverage_allowlist.txt), so the rest of the
  # suite runs at the speed of a plain sanitizer build (the sanitizer runtime stubs the hooks out
  # in the test binaries).
  target_compile_options(stobench_options INTERFACE -fsanitize=fuzzer-no-link
                         -fsanitize-coverage-allowlist=${PROJECT_SOURCE_DIR}/tests/fuzz/coverage_allowlist.txt)
endif()

# The heavy third-party headers, precompiled once and reused by every target (REUSE_FROM needs
# the same flags and definitions everywhere: no target adds a definition of its own). Ceres brings
# definitions of its own (glog, gflags), so its users share a second header, with its Jet.
set(STOBENCH_PCH_HEADERS <Eigen/Core> <Eigen/Cholesky> <Eigen/LU> <nlohmann/json.hpp> <algorithm>
    <cmath> <filesystem> <map> <optional> <string> <variant> <vector>)
if(STOBENCH_PCH AND STOBENCH_BUILD_BENCH)
  add_library(stobench_pch OBJECT cmake/pch.cc)
  target_link_libraries(stobench_pch PRIVATE stobench_options Eigen3::Eigen nlohmann_json::nlohmann_json)
  target_precompile_headers(stobench_pch PRIVATE ${STOBENCH_PCH_HEADERS})
  add_library(stobench_ceres_pch OBJECT cmake/pch.cc)
  target_link_libraries(stobench_ceres_pch PRIVATE stobench_options Eigen3::Eigen nlohmann_json::nlohmann_json
                        Ceres::ceres)
  target_precompile_headers(stobench_ceres_pch PRIVATE ${STOBENCH_PCH_HEADERS} <ceres/jet.h>)
endif()
# stobench_use_pch(FROM pch_target target...): compile the targets with pch_target's header.
function(stobench_use_pch)
  cmake_parse_arguments(ARG "" "FROM" "" ${ARGN})
  if(TARGET stobench_pch)
    foreach(target IN LISTS ARG_UNPARSED_ARGUMENTS)
      target_precompile_headers(${target} REUSE_FROM ${ARG_FROM})
    endforeach()
  endif()
endfunction()

# Each target's sources compiled as one translation unit: every unit of the bench spends most of its
# compile on the same inline code of the headers (nlohmann-json, CLI11, Eigen, the estimators),
# emitted and optimized again in each. The command line's eleven files under the sanitizers: 243 s
# of CPU as eleven units, 68 s as one. Only our own targets: a consumer's are created outside.
if(STOBENCH_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 0)
endif()

include(GNUInstallDirs)
add_subdirectory(estimators)
add_subdirectory(plants)
if(STOBENCH_BUILD_BENCH)
  add_subdirectory(identification)
  add_subdirectory(bench)
endif()
if(STOBENCH_INSTALL)
  include(cmake/install.cmake)
endif()
if(STOBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(STOBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
  if(STOBENCH_UNITY)
    include(cmake/fuzz_coverage.cmake)
    stobench_keep_fuzzed_sources_out_of_unity(${PROJECT_SOURCE_DIR}/tests/fuzz/coverage_allowlist.txt)
  endif()
endif()

message(STATUS "stobench ${PROJECT_VERSION}: build type ${CMAKE_BUILD_TYPE}, werror=${STOBENCH_WERROR}, "
               "bench=${STOBENCH_BUILD_BENCH}, tests=${STOBENCH_BUILD_TESTS}, benchmarks=${STOBENCH_BUILD_BENCHMARKS}, "
               "sanitize=${STOBENCH_SANITIZE}, fuzz=${STOBENCH_FUZZ}")
