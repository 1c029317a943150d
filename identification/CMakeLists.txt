# Recorded runs: the CSV log reader and writer (no Ceres), and the Ceres friction fits.
add_library(logs log_csv.cc log_generator.cc)
target_link_libraries(logs PUBLIC plants)

add_library(identification friction_identification.cc)
target_link_libraries(identification PUBLIC logs estimators Ceres::ceres)
stobench_use_pch(FROM stobench_pch logs identification)
