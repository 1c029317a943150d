# The bench's bridge to identification: identification files as the source of a run's gains and
# model, logs simulated from scenarios, and estimators run on recorded logs.
add_library(bench_identification closed_loop_replay.cc identification_logs.cc identification_source.cc log_estimation.cc)
target_link_libraries(bench_identification PUBLIC bench_study identification)
stobench_use_pch(FROM stobench_ceres_pch bench_identification)
