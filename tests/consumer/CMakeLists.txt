# A controller's project that uses stobench as a library, as a user would write it: found in an
# installed prefix (or the Debian package) by find_package, or built from source by
# add_subdirectory. tests/consumer/consumer_test.sh builds it all three ways.
cmake_minimum_required(VERSION 3.22)
project(stobench_consumer LANGUAGES CXX)

set(STOBENCH_SOURCE_DIR "" CACHE PATH "stobench's sources, to build it with add_subdirectory instead of find_package")
if(STOBENCH_SOURCE_DIR)
  add_subdirectory(${STOBENCH_SOURCE_DIR} stobench)
else()
  find_package(stobench 0.1 CONFIG REQUIRED)
endif()

add_executable(observe_log observe_log.cc)
target_link_libraries(observe_log PRIVATE stobench::observers)
