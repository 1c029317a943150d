#include "bench/registry/tuned_params.h"

#include <stdexcept>
#include <string>

namespace stobench {

nlohmann::json tuned_params(std::string_view name, const ScenarioKnowledge& k) {
  if (name == "super_twisting") {
    const SuperTwistingGains g = super_twisting_rule(k);
    return {{"alpha", g.alpha}, {"lambda", g.lambda}};
  }
  if (name == "luenberger") {
    const LuenbergerDesign d = luenberger_rule(k);
    return {{"omega_n", d.omega_n}, {"zeta", d.zeta}};
  }
  if (name == "high_gain") {
    const HighGainDesign d = high_gain_rule(k);
    return {{"a1", d.a1}, {"a2", d.a2}, {"epsilon", d.epsilon}};
  }
  if (name == "kalman" || name == "kalman_ca") {
    const KalmanDesign d = kalman_rule(k, name == "kalman" ? 2 : 3);
    return {{"noise_density", d.noise_density}, {"measurement_variance", d.measurement_variance}};
  }
  if (name == "ekf" || name == "ekf_friction") {
    const bool augment = name == "ekf_friction";
    const EkfDesign d = ekf_rule(k, augment);
    nlohmann::json p = {{"measurement_variance", d.measurement_variance},
                        {"acceleration_density", d.acceleration_density},
                        {"initial_position_variance", d.initial_position_variance},
                        {"initial_velocity_variance", d.initial_velocity_variance}};
    if (augment) {
      p["friction_walk_density"] = d.friction_walk_density;
      p["initial_friction_variance"] = d.initial_friction_variance;
      p["friction_sign_width"] = d.friction_sign_width;
    }
    return p;
  }
  if (name == "levant") return {{"lipschitz_bound", levant_rule(k)}};
  throw std::invalid_argument("tuned_params: unknown estimator \"" + std::string(name) + "\"");
}

nlohmann::json to_json(const ScenarioKnowledge& k) {
  return {{"delta", k.delta},
          {"noise_std", k.noise_std},
          {"f_plus", k.f_plus},
          {"acceleration_bound", k.acceleration_bound},
          {"initial_position_spread", k.initial_position_spread},
          {"initial_velocity_spread", k.initial_velocity_spread},
          {"condition5_q", k.condition5_q}};
}

}  // namespace stobench
