# The bench's bridge to identification: identification files as the source of a run's gains and
# model, and logs simulated from scenarios.
add_library(bench_identification identification_logs.cc identification_source.cc)
target_link_libraries(bench_identification PUBLIC bench_study identification)
stobench_use_pch(FROM stobench_ceres_pch bench_identification)
