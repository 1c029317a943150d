# The runner, metrics, result files and the stobench command line.

# The commit that built the binary, refreshed at every build (cheap: rewritten only on change).
set(STOBENCH_GIT_COMMIT_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/git_commit.cc)
add_custom_target(stobench_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${STOBENCH_GIT_COMMIT_SOURCE}
          -P ${PROJECT_SOURCE_DIR}/cmake/write_git_commit.cmake
  BYPRODUCTS ${STOBENCH_GIT_COMMIT_SOURCE}
  COMMENT "Recording the git commit for result provenance")

string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
add_library(bench_core
  bench_report.cc
  case_spec.cc
  cell_runner.cc
  discretization_study.cc
  error_metrics.cc
  gain_tuner.cc
  json_reader.cc
  estimator_set.cc
  nelder_mead.cc
  paper_example.cc
  progress_bar.cc
  provenance.cc
  result_table.cc
  scenario.cc
  statistics.cc
  study_runner.cc
  theorem2_sweep.cc
  ${STOBENCH_GIT_COMMIT_SOURCE})
add_dependencies(bench_core stobench_git_commit)
find_package(Threads REQUIRED)
target_link_libraries(bench_core PUBLIC plants estimators Threads::Threads)
target_compile_definitions(bench_core PRIVATE
  STOBENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  STOBENCH_CXX_FLAGS="${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} -ffp-contract=off"
  STOBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

# Identification files as the source of a run's gains and model, and logs simulated from scenarios.
add_library(bench_identification identification_logs.cc identification_source.cc)
target_link_libraries(bench_identification PUBLIC bench_core identification)

add_executable(stobench stobench_main.cc bench_report_commands.cc discretization_commands.cc identify_commands.cc
               paper_commands.cc plant_commands.cc run_commands.cc tune_commands.cc)
target_link_libraries(stobench PRIVATE bench_core bench_identification CLI11::CLI11)

# The timings (Google Benchmark): step cost against hand-written floors, and the whole simulation.
# scripts/bench.sh runs them and renders results/bench/ with `stobench bench-report`.
if(STOBENCH_BUILD_BENCHMARKS)
  add_executable(stobench_benchmarks benchmark_main.cc benchmark_inputs.cc simulation_benchmark.cc
                 step_cost_benchmark.cc step_cost_baselines_benchmark.cc)
  target_link_libraries(stobench_benchmarks PRIVATE bench_core benchmark::benchmark)
endif()
