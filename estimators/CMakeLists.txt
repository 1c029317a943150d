# The estimator interface and every observer: header-only templates, plus the gain rules.
add_library(estimators gain_design.cc tuning_rules.cc)
target_link_libraries(estimators PUBLIC stobench_options Eigen3::Eigen nlohmann_json::nlohmann_json)
target_link_libraries(estimators PUBLIC Ceres::ceres)
stobench_use_pch(FROM stobench_pch estimators)
