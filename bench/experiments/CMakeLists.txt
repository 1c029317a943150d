# The paper's experiments: its example (Section 4), Theorem 2's δ sweep, the discretization study.
add_library(bench_experiments discretization_study.cc paper_example.cc theorem2_sweep.cc)
target_link_libraries(bench_experiments PUBLIC bench_study)
stobench_use_pch(FROM stobench_pch bench_experiments)
