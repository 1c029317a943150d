# stobench::plants: mechanical models, friction laws, controllers, sensors, sampling and the truth
# simulator, with their JSON descriptions. Header-only templates on top of stobench::observers.
add_library(stobench_plants INTERFACE)
add_library(stobench::plants ALIAS stobench_plants)
set_target_properties(stobench_plants PROPERTIES EXPORT_NAME plants)
target_link_libraries(stobench_plants INTERFACE stobench_observers nlohmann_json::nlohmann_json)
