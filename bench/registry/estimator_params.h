#pragma once
// What each estimator was built with, as JSON for the bench's tables and cell files: its gains,
// δ, discrete scheme and the model it knows. The observers themselves know no JSON (a controller
// that links them needs only Eigen); these functions read their public accessors.

#include <nlohmann/json.hpp>

#include "stobench/estimators/extended_kalman_filter.h"
#include "stobench/estimators/high_gain_observer.h"
#include "stobench/estimators/kalman_filter.h"
#include "stobench/estimators/levant_differentiator.h"
#include "stobench/estimators/luenberger_observer.h"
#include "stobench/estimators/super_twisting_observer.h"
#include "stobench/plants/json_description.h"

namespace stobench {

/// The model's own description, or "user_model" for a model without describe().
template <class Model>
nlohmann::json describe_model(const Model& model) {
  if constexpr (requires { model.describe(); }) {
    return model.describe();
  } else {
    return "user_model";
  }
}

/// Levant's differentiator knows no model.
template <int N>
nlohmann::json describe_model(const ZeroModel<N>&) {
  return {{"model", "none"}};
}

template <NominalModel Model>
nlohmann::json estimator_params(const SuperTwistingObserver<Model>& e) {
  return {{"alpha", to_json_array(e.gains().alpha)},
          {"lambda", to_json_array(e.gains().lambda)},
          {"delta", e.delta()},
          {"discretization", discretization_name(e.options().discretization)},
          {"injection_time_constant", e.options().injection_time_constant},
          {"model", describe_model(e.model())}};
}

template <NominalModel Model>
nlohmann::json estimator_params(const LuenbergerObserver<Model>& e) {
  return {{"omega_n", to_json_array(e.gains().omega_n)},
          {"zeta", to_json_array(e.gains().zeta)},
          {"delta", e.delta()},
          {"discretization", "predictor_corrector_pole_matched"},
          {"l1", to_json_array(e.l1())},
          {"l2", to_json_array(e.l2())},
          {"model", describe_model(e.model())}};
}

template <NominalModel Model>
nlohmann::json estimator_params(const HighGainObserver<Model>& e) {
  return {{"a1", to_json_array(e.gains().a1)},           {"a2", to_json_array(e.gains().a2)},
          {"epsilon", to_json_array(e.gains().epsilon)}, {"delta", e.delta()},
          {"discretization", "bilinear_tustin"},         {"model", describe_model(e.model())}};
}

template <NominalModel Model, bool kAugmentFriction>
nlohmann::json estimator_params(const ExtendedKalmanFilter<Model, kAugmentFriction>& e) {
  const auto& p = e.parameters();
  nlohmann::json j = {{"measurement_variance", to_json_array(p.measurement_variance)},
                      {"acceleration_density", to_json_array(p.acceleration_density)},
                      {"initial_position_variance", to_json_array(p.initial_position_variance)},
                      {"initial_velocity_variance", to_json_array(p.initial_velocity_variance)},
                      {"delta", e.delta()},
                      {"process_model", "rk4_zoh_autodiff_jacobian"},
                      {"covariance_update", "joseph"},
                      {"augment_friction", kAugmentFriction},
                      {"model", describe_model(e.model())}};
  if constexpr (kAugmentFriction) {
    j["friction_walk_density"] = to_json_array(p.friction_walk_density);
    j["initial_friction_variance"] = to_json_array(p.initial_friction_variance);
    j["friction_sign_width"] = p.friction_sign_width;
  }
  return j;
}

template <int N, int kOrder>
nlohmann::json estimator_params(const KalmanFilter<N, kOrder>& e) {
  nlohmann::json gains = nlohmann::json::array();
  for (int j = 0; j < N; ++j) gains.push_back(to_json_array(e.gain(j)));
  return {{"noise_density", to_json_array(e.parameters().noise_density)},
          {"measurement_variance", to_json_array(e.parameters().measurement_variance)},
          {"delta", e.delta()},
          {"kinematic_model", kOrder == 2 ? "constant_velocity" : "constant_acceleration"},
          {"steady_state_gain", gains}};
}

template <int N>
nlohmann::json estimator_params(const LevantDifferentiator<N>& e) {
  nlohmann::json p = estimator_params(e.super_twisting());
  p["lipschitz_bound"] = to_json_array(e.lipschitz_bound());
  p["gain_rule"] = "levant_1998: lambda = 1.5 sqrt(L), alpha = 1.1 L";
  return p;
}

}  // namespace stobench
