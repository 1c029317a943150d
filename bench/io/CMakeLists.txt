# JSON input with error paths, provenance, atomic writes, directory locks and stop signals, progress, trace CSV.

# The commit that built the binary, refreshed at every build (cheap: rewritten only on change).
set(STOBENCH_GIT_COMMIT_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cc)
add_custom_target(stobench_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${STOBENCH_GIT_COMMIT_SOURCE}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_git_commit.cmake
  BYPRODUCTS ${STOBENCH_GIT_COMMIT_SOURCE}
  COMMENT "Recording the git commit for result provenance")

# The compiler and flags, written into a source rather than passed as definitions, so every
# target compiles with the same definitions and can share one precompiled header.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
set(STOBENCH_BUILD_COMPILER "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} -ffp-contract=off -fno-math-errno" STOBENCH_BUILD_FLAGS)
configure_file(build_info.cc.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc @ONLY)

add_library(bench_io directory_lock.cc json_document.cc json_reader.cc progress_bar.cc provenance.cc stop_signals.cc ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc
            ${STOBENCH_GIT_COMMIT_SOURCE})
add_dependencies(bench_io stobench_git_commit)
target_link_libraries(bench_io PUBLIC stobench::observers nlohmann_json::nlohmann_json stobench_options)
stobench_use_pch(FROM stobench_pch bench_io)
