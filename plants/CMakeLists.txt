# Mechanical models, friction laws, controllers, sensors, sampling and the truth simulator:
# header-only templates.
add_library(plants INTERFACE)
target_link_libraries(plants INTERFACE estimators)
