# Error metrics of an estimate against the truth, divergence, statistics over seeds.
add_library(bench_metrics error_metrics.cc statistics.cc)
target_link_libraries(bench_metrics PUBLIC estimators)
stobench_use_pch(FROM stobench_pch bench_metrics)
