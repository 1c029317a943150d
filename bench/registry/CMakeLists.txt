# Estimators, plants, friction laws and controllers by name, from JSON.
add_library(bench_registry estimator_set.cc input_catalogue.cc rule_knowledge.cc tuned_params.cc)
target_link_libraries(bench_registry PUBLIC bench_io stobench::plants)
stobench_use_pch(FROM stobench_pch bench_registry)
