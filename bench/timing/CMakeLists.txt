# The timings: the report of a Google Benchmark run against its targets, and (Google Benchmark)
# the step cost of every estimator against hand-written floors, the whole simulation against a
# floor loop, a study cell against its estimators' step costs and its truth, Monte Carlo replicates
# stepped together against one after another, the friction fit, and our sine against the C
# library's.
# scripts/bench.sh runs them and renders results/bench/ with `stobench bench-report`.
add_library(bench_timing_report bench_report.cc)
target_link_libraries(bench_timing_report PUBLIC bench_io)
stobench_use_pch(FROM stobench_pch bench_timing_report)

if(STOBENCH_BUILD_BENCHMARKS)
  add_executable(stobench_benchmarks benchmark_main.cc benchmark_inputs.cc simulation_benchmark.cc
                 step_cost_benchmark.cc step_cost_baselines_benchmark.cc study_cell_benchmark.cc
                 replicate_batching_benchmark.cc identification_benchmark.cc trig_benchmark.cc)
  target_link_libraries(stobench_benchmarks PRIVATE bench_experiments identification benchmark::benchmark)
  # The study cell's scenario, read where it is in the source tree.
  target_compile_definitions(stobench_benchmarks PRIVATE STOBENCH_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/bench/scenarios")
  stobench_use_pch(FROM stobench_ceres_pch stobench_benchmarks)
  # build/bench/stobench_benchmarks, beside the command line.
  set_target_properties(stobench_benchmarks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
