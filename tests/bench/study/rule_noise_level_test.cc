// A tuning rule without noise_std takes the sensor's noise level from the scenario's measurement
// section, encoder quantization included: σ_eff² = σ² + r²/12.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bench/registry/tuned_params.h"
#include "bench/study/case_spec.h"
#include "bench/study/scenario.h"

namespace stobench {
namespace {

nlohmann::json kalman_by_rule(const nlohmann::json& measurement) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "rule_noise",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.5], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-4, "duration": 0.01},
    "estimators": [{"name": "kalman", "params": {"rule": "default", "f_plus": 10, "acceleration_bound": 80}}]
  })");
  j["measurement"] = measurement;
  return j;
}

/// The Kalman filter's parameters by its rule, computed here from the noise level sigma.
nlohmann::json expected_kalman(double sigma) {
  ScenarioKnowledge k;
  k.delta = 1e-4;
  k.noise_std = sigma;
  k.f_plus = 10;
  k.acceleration_bound = 80;
  return tuned_params("kalman", k);
}

TEST(RuleNoiseLevel, IncludesTheEncodersQuantization) {
  // At δ = 1e-4 the rule's floor B / ω_s² = 80 / (2π / 20e-4)² = 8.1e-6 is far below either level,
  // so the measurement variance r_kf is σ_eff² itself.
  const double r = 2 * std::numbers::pi / 4096;  // rad per count
  const nlohmann::json quantized = {{"quantization", {{"counts_per_revolution", 4096}}}};
  const nlohmann::json params =
      parse_case(parse_scenario(kalman_by_rule(quantized), "inline").grid[0].scenario, "inline").estimators[0].params;
  EXPECT_DOUBLE_EQ(params.at("measurement_variance").get<double>(), r * r / 12);
  const nlohmann::json expected = expected_kalman(r / std::sqrt(12.0));
  EXPECT_DOUBLE_EQ(params.at("noise_density").get<double>(), expected.at("noise_density").get<double>());
  // With Gaussian noise too, the two add as variances.
  const nlohmann::json both = {{"noise", {{"kind", "gaussian"}, {"std", 1e-3}}},
                               {"quantization", {{"counts_per_revolution", 4096}}}};
  const nlohmann::json both_params =
      parse_case(parse_scenario(kalman_by_rule(both), "inline").grid[0].scenario, "inline").estimators[0].params;
  EXPECT_DOUBLE_EQ(both_params.at("measurement_variance").get<double>(), 1e-6 + r * r / 12);
}

}  // namespace
}  // namespace stobench
