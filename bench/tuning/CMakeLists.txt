# Gains tuned by a seeded Nelder–Mead search over studies.
add_library(bench_tuning gain_tuner.cc nelder_mead.cc)
target_link_libraries(bench_tuning PUBLIC bench_study)
stobench_use_pch(FROM stobench_pch bench_tuning)
