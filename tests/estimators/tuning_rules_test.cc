#include "stobench/estimators/tuning_rules.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>
#include <numbers>

#include "stobench/estimators/kalman_filter.h"

namespace stobench {
namespace {

ScenarioKnowledge noisy() {
  // ω = sqrt(B/σ) = 10 rad/s at δ = 1e-3: ωδ = 0.01, far inside the sampling limit.
  return {.delta = 1e-3, .noise_std = 0.1, .f_plus = 10.0, .acceleration_bound = 10.0};
}

TEST(TuningRules, BandwidthIsNoiseLimitedOrSamplingLimited) {
  EXPECT_DOUBLE_EQ(observer_bandwidth(noisy(), 10.0), 10.0);
  ScenarioKnowledge clean = noisy();
  clean.noise_std = 0.0;
  EXPECT_DOUBLE_EQ(observer_bandwidth(clean, 10.0), sampling_bandwidth(clean.delta));
  EXPECT_DOUBLE_EQ(sampling_bandwidth(1e-3), 2.0 * std::numbers::pi / 20.0 * 1e3);
}

TEST(TuningRules, KalmanRuleGivesButterworthPolesAtTheRuleBandwidth) {
  // The rule's claim: the constant-velocity filter with q_w = r δ ω⁴ has, in the continuous
  // limit, the poles ω e^{±i 3π/4}. Its discrete error poles z = eig((I − K H) F) mapped back
  // by s = ln(z)/δ must match within 1 % in modulus and 0.01 rad in angle (ωδ = 0.01: the
  // discrete-to-continuous discrepancy is O(ωδ)).
  const ScenarioKnowledge k = noisy();
  const nlohmann::json p = tuned_params("kalman", k);
  const KalmanFilter<1, 2> kf(
      {Vec<1>(p["noise_density"].get<double>()), Vec<1>(p["measurement_variance"].get<double>())}, k.delta);
  Mat<2> i_kh = Mat<2>::Identity();
  i_kh.col(0) -= kf.gain(0);
  const Eigen::Vector2cd z = (i_kh * KalmanFilter<1, 2>::transition_matrix(k.delta)).eigenvalues();
  for (int i = 0; i < 2; ++i) {
    const std::complex<double> s = std::log(z[i]) / k.delta;
    EXPECT_NEAR(std::abs(s) / 10.0, 1.0, 0.01);
    EXPECT_NEAR(std::abs(std::arg(s)), 3.0 * std::numbers::pi / 4.0, 0.01);
  }
}

TEST(TuningRules, LinearObserversShareTheBandwidth) {
  const ScenarioKnowledge k = noisy();
  EXPECT_DOUBLE_EQ(tuned_params("luenberger", k)["omega_n"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(tuned_params("high_gain", k)["epsilon"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(tuned_params("levant", k)["lipschitz_bound"].get<double>(), 10.0);
  EXPECT_THROW(tuned_params("nope", k), std::invalid_argument);
  ScenarioKnowledge bad = k;
  bad.f_plus = -1.0;
  EXPECT_THROW(tuned_params("luenberger", bad), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
