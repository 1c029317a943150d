# Recorded runs: the CSV log reader and writer and zero-phase filters (no Ceres), and the friction fits.
add_library(logs log_csv.cc log_generator.cc zero_phase_filter.cc)
target_link_libraries(logs PUBLIC stobench::plants stobench_options)

add_library(identification fit_progress.cc friction_identification.cc inverse_dynamics_fit.cc)
target_link_libraries(identification PUBLIC logs Ceres::ceres)
stobench_use_pch(FROM stobench_pch logs)
stobench_use_pch(FROM stobench_ceres_pch identification)
