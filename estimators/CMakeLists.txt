# stobench::observers: the estimator interface, every observer, the gain design and checks and the
# tuning rules. Header-only templates plus the gain rules; it needs Eigen only, so a real-time
# controller can link it. Our warnings and -ffp-contract=off stay on our own compile lines.
add_library(stobench_observers STATIC gain_design.cc tuning_rules.cc)
add_library(stobench::observers ALIAS stobench_observers)
set_target_properties(stobench_observers PROPERTIES EXPORT_NAME observers POSITION_INDEPENDENT_CODE ON)
target_compile_features(stobench_observers PUBLIC cxx_std_20)
target_include_directories(stobench_observers PUBLIC $<BUILD_INTERFACE:${STOBENCH_BUILD_INCLUDE_DIR}>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(stobench_observers PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:stobench_options>)
