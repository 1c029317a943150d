#include "stobench/estimators/tuning_rules.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "stobench/estimators/gain_design.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {

namespace {

// Each rule checks the knowledge it reads, and only that: a model-free rule needs no f+.
void require_f_plus(const ScenarioKnowledge& k) { require_positive(k.f_plus, "knowledge.f_plus"); }
void require_acceleration_bound(const ScenarioKnowledge& k) {
  require_positive(k.acceleration_bound, "knowledge.acceleration_bound");
}

}  // namespace

double sampling_bandwidth(double delta) {
  require_positive(delta, "sampling_bandwidth: delta");
  return 2.0 * std::numbers::pi / (20.0 * delta);
}

double effective_noise_std(const ScenarioKnowledge& k, double unknown_acceleration_bound) {
  require_positive(unknown_acceleration_bound, "effective_noise_std: unknown acceleration bound");
  require_non_negative(k.noise_std, "knowledge.noise_std");
  const double omega_s = sampling_bandwidth(k.delta);
  return std::max(k.noise_std, unknown_acceleration_bound / (omega_s * omega_s));
}

double observer_bandwidth(const ScenarioKnowledge& k, double unknown_acceleration_bound) {
  return std::sqrt(unknown_acceleration_bound / effective_noise_std(k, unknown_acceleration_bound));
}

SuperTwistingGains super_twisting_rule(const ScenarioKnowledge& k) {
  require_f_plus(k);
  require(std::isfinite(k.condition5_q) && k.condition5_q > 0.0 && k.condition5_q < 1.0,
          "knowledge.condition5_q must lie strictly between 0 and 1, got " + describe_value(k.condition5_q));
  return design_gains_condition5(k.f_plus, k.condition5_q);
}

LuenbergerDesign luenberger_rule(const ScenarioKnowledge& k) {
  require_f_plus(k);
  return {observer_bandwidth(k, k.f_plus), std::numbers::sqrt2 / 2.0};
}

HighGainDesign high_gain_rule(const ScenarioKnowledge& k) {
  require_f_plus(k);
  return {2.0, 1.0, 1.0 / observer_bandwidth(k, k.f_plus)};
}

KalmanDesign kalman_rule(const ScenarioKnowledge& k, int kinematic_order) {
  require_acceleration_bound(k);
  require(kinematic_order == 2 || kinematic_order == 3, "kalman_rule: kinematic_order must be 2 or 3");
  const double sigma = effective_noise_std(k, k.acceleration_bound);
  const double omega = observer_bandwidth(k, k.acceleration_bound);
  const double r = sigma * sigma;
  return {r * k.delta * std::pow(omega, 2 * kinematic_order), r};
}

EkfDesign ekf_rule(const ScenarioKnowledge& k, bool augment_friction) {
  require_f_plus(k);
  require_positive(k.initial_position_spread, "knowledge.initial_position_spread");
  require_positive(k.initial_velocity_spread, "knowledge.initial_velocity_spread");
  const double sigma = effective_noise_std(k, k.f_plus);
  const double omega = observer_bandwidth(k, k.f_plus);
  EkfDesign d;
  d.measurement_variance = sigma * sigma;
  d.acceleration_density = d.measurement_variance * k.delta * std::pow(omega, 4);
  d.initial_position_variance = k.initial_position_spread * k.initial_position_spread;
  d.initial_velocity_variance = k.initial_velocity_spread * k.initial_velocity_spread;
  if (augment_friction) {
    d.friction_walk_density = d.acceleration_density;
    d.initial_friction_variance = k.f_plus * k.f_plus;
    d.friction_sign_width = k.f_plus / omega;
  }
  return d;
}

double levant_rule(const ScenarioKnowledge& k) {
  require_acceleration_bound(k);
  return k.acceleration_bound;
}

}  // namespace stobench
