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
option(STOBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STOBENCH_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
option(STOBENCH_CCACHE "Compile through ccache when it is installed" ON)

if(STOBENCH_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(STOBENCH_CCACHE_PROGRAM ccache)
  if(STOBENCH_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${STOBENCH_CCACHE_PROGRAM})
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
if(STOBENCH_SANITIZE OR STOBENCH_FUZZ)
  set(sanitizers address,undefined)
  target_compile_options(stobench_options INTERFACE -fsanitize=${sanitizers} -fno-sanitize-recover=all
                         -fno-omit-frame-pointer -g)
  target_link_options(stobench_options INTERFACE -fsanitize=${sanitizers})
endif()
if(STOBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STOBENCH_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  target_compile_options(stobench_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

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
