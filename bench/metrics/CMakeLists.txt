# Error metrics of an estimate against the truth, divergence, statistics over seeds.
add_library(bench_metrics error_metrics.cc statistics.cc)
target_link_libraries(bench_metrics PUBLIC stobench::observers nlohmann_json::nlohmann_json stobench_options)
stobench_use_pch(FROM stobench_pch bench_metrics)
