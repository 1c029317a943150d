#include "stobench/estimators/tuning_rules.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "stobench/estimators/gain_design.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {

void ScenarioKnowledge::validate() const {
  require_positive(delta, "knowledge.delta");
  require_non_negative(noise_std, "knowledge.noise_std");
  require_positive(f_plus, "knowledge.f_plus");
  require_positive(acceleration_bound, "knowledge.acceleration_bound");
  require_positive(initial_position_spread, "knowledge.initial_position_spread");
  require_positive(initial_velocity_spread, "knowledge.initial_velocity_spread");
  require(std::isfinite(condition5_q) && condition5_q > 0.0 && condition5_q < 1.0,
          "knowledge.condition5_q must lie strictly between 0 and 1, got " + describe_value(condition5_q));
}

nlohmann::json ScenarioKnowledge::describe() const {
  return {{"delta", delta},
          {"noise_std", noise_std},
          {"f_plus", f_plus},
          {"acceleration_bound", acceleration_bound},
          {"initial_position_spread", initial_position_spread},
          {"initial_velocity_spread", initial_velocity_spread},
          {"condition5_q", condition5_q}};
}

double sampling_bandwidth(double delta) {
  require_positive(delta, "sampling_bandwidth: delta");
  return 2.0 * std::numbers::pi / (20.0 * delta);
}

double effective_noise_std(const ScenarioKnowledge& k, double unknown_acceleration_bound) {
  require_positive(unknown_acceleration_bound, "effective_noise_std: unknown acceleration bound");
  const double omega_s = sampling_bandwidth(k.delta);
  return std::max(k.noise_std, unknown_acceleration_bound / (omega_s * omega_s));
}

double observer_bandwidth(const ScenarioKnowledge& k, double unknown_acceleration_bound) {
  return std::sqrt(unknown_acceleration_bound / effective_noise_std(k, unknown_acceleration_bound));
}

namespace {

nlohmann::json ekf_params(const ScenarioKnowledge& k, bool augment) {
  const double sigma = effective_noise_std(k, k.f_plus);
  const double omega = observer_bandwidth(k, k.f_plus);
  const double r = sigma * sigma;
  const double q_v = r * k.delta * std::pow(omega, 4);
  nlohmann::json p = {{"measurement_variance", r},
                      {"acceleration_density", q_v},
                      {"initial_position_variance", k.initial_position_spread * k.initial_position_spread},
                      {"initial_velocity_variance", k.initial_velocity_spread * k.initial_velocity_spread}};
  if (augment) {
    p["friction_walk_density"] = q_v;
    p["initial_friction_variance"] = k.f_plus * k.f_plus;
    p["friction_sign_width"] = k.f_plus / omega;
  }
  return p;
}

}  // namespace

nlohmann::json tuned_params(std::string_view name, const ScenarioKnowledge& k) {
  k.validate();
  if (name == "super_twisting") {
    const SuperTwistingGains g = design_gains_condition5(k.f_plus, k.condition5_q);
    return {{"alpha", g.alpha}, {"lambda", g.lambda}};
  }
  if (name == "luenberger") {
    return {{"omega_n", observer_bandwidth(k, k.f_plus)}, {"zeta", std::numbers::sqrt2 / 2.0}};
  }
  if (name == "high_gain") {
    return {{"a1", 2.0}, {"a2", 1.0}, {"epsilon", 1.0 / observer_bandwidth(k, k.f_plus)}};
  }
  if (name == "kalman" || name == "kalman_ca") {
    const double sigma = effective_noise_std(k, k.acceleration_bound);
    const double omega = observer_bandwidth(k, k.acceleration_bound);
    const double r = sigma * sigma;
    const int power = name == "kalman" ? 4 : 6;
    return {{"noise_density", r * k.delta * std::pow(omega, power)}, {"measurement_variance", r}};
  }
  if (name == "ekf") return ekf_params(k, false);
  if (name == "ekf_friction") return ekf_params(k, true);
  if (name == "levant") return {{"lipschitz_bound", k.acceleration_bound}};
  throw std::invalid_argument("tuned_params: unknown estimator \"" + std::string(name) + "\"");
}

}  // namespace stobench
