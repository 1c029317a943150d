#include "bench/metrics/error_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/bench/metrics/multi_pass_metrics.h"

namespace stobench {
namespace {

std::vector<double> times(int n, double dt) {
  std::vector<double> t(n);
  for (int k = 0; k < n; ++k) t[k] = k * dt;
  return t;
}

TEST(ErrorMetrics, StepIntoTheBand) {
  const std::vector<double> t = times(200, 0.01);
  std::vector<double> e(200);
  for (int k = 0; k < 200; ++k) e[k] = t[k] < 1.0 ? 2.0 : 0.001 * (k % 3);
  const ErrorMetrics m = compute_error_metrics(t, e, 0.01);
  ASSERT_TRUE(m.convergence_time.has_value());
  EXPECT_NEAR(*m.convergence_time, 1.0, 1e-12);
  EXPECT_EQ(m.peak, 2.0);
  EXPECT_EQ(m.max_after_convergence, 0.002);
  // k = 100..199: 34 samples of 1e-3, 33 of 2e-3, 33 of 0.
  EXPECT_NEAR(m.rms_after_convergence, 1e-3 * std::sqrt((34.0 + 33.0 * 4.0) / 100.0), 1e-15);
}

TEST(ErrorMetrics, ExponentialDecayConvergesAtTheLogOfTheBand) {
  // |e| = e^{-t} enters 1e-2 at t = ln 100, to within one sample (1e-3).
  const std::vector<double> t = times(10001, 1e-3);
  std::vector<double> e(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) e[k] = std::exp(-t[k]);
  const ErrorMetrics m = compute_error_metrics(t, e, 1e-2);
  ASSERT_TRUE(m.convergence_time.has_value());
  EXPECT_NEAR(*m.convergence_time, std::log(100.0), 1e-3);
  EXPECT_LE(m.max_after_convergence, 1e-2);
}

TEST(ErrorMetrics, ASignalThatNeverConvergesHasNoConvergenceTime) {
  const std::vector<double> t = times(100, 0.1);
  std::vector<double> e(100);
  for (int k = 0; k < 100; ++k) e[k] = 1.0 + 0.1 * std::sin(k);  // always above the band
  const ErrorMetrics m = compute_error_metrics(t, e, 0.5);
  EXPECT_FALSE(m.convergence_time.has_value());
  EXPECT_TRUE(std::isnan(m.max_after_convergence));
  EXPECT_TRUE(to_json(m)["convergence_time"].is_null());
}

TEST(ErrorMetrics, ALastMomentDipIsNotConvergenceWithADwellTime) {
  const std::vector<double> t = times(100, 0.01);  // 0 .. 0.99 s
  std::vector<double> e(100, 1.0);
  e[98] = e[99] = 0.0;  // inside for the last 0.01 s only
  EXPECT_TRUE(compute_error_metrics(t, e, 0.5).convergence_time.has_value());
  EXPECT_FALSE(compute_error_metrics(t, e, 0.5, 0.1).convergence_time.has_value());
  EXPECT_TRUE(compute_error_metrics(t, e, 0.5, 0.01).convergence_time.has_value());
}

TEST(ErrorMetrics, NaNCountsAsOutsideTheBand) {
  const std::vector<double> t = times(4, 1.0);
  const std::vector<double> e = {0.0, 0.0, NAN, 0.0};
  const ErrorMetrics m = compute_error_metrics(t, e, 1.0);
  ASSERT_TRUE(m.convergence_time.has_value());
  EXPECT_EQ(*m.convergence_time, 3.0);
}

TEST(ErrorMetrics, OnePassIsTheMultiPassFormBitForBit) {
  // A decaying oscillation that leaves and enters the band many times, with a NaN in its transient,
  // for dwell times that the converged part meets and does not meet; then the same signal never
  // inside the band and inside from the first sample on.
  const std::vector<double> t = times(3000, 1e-3);
  std::vector<double> e(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) e[k] = std::abs(std::exp(-2.0 * t[k]) * std::cos(35.0 * t[k] + 0.3));
  e[400] = NAN;
  for (double band : {0.02, 1e-9, 2.0}) {
    for (double dwell : {0.0, 0.5, 1.5}) {
      testing::expect_same_metrics(testing::multi_pass_error_metrics(t, e, band, dwell),
                                   compute_error_metrics(t, e, band, dwell));
    }
  }
}

TEST(ErrorMetrics, WindowErrorsOfARampAreItsClosedForm) {
  // |e(t_k)| = t_k = k / 100 for k = 0..100; the window [0.195, 0.505] holds k = 20..50 (its ends fall
  // between samples, so no tie): RMS = 0.01 √(Σ k² / 31) with Σ_{20}^{50} k² = 40455, max = 0.5.
  std::vector<double> t, e;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(k / 100.0);
    e.push_back(k / 100.0);
  }
  const WindowErrors w = window_errors(t, e, 0.195, 0.505);
  EXPECT_NEAR(w.rms, 0.01 * std::sqrt(40455.0 / 31.0), 1e-15);
  EXPECT_DOUBLE_EQ(w.max, 0.5);
  // A signal that never enters any band still has its window errors; an empty window has none.
  EXPECT_DOUBLE_EQ(window_errors(t, std::vector<double>(t.size(), 3.0), 0.0, 1.0).rms, 3.0);
  EXPECT_TRUE(std::isnan(window_errors(t, e, 0.001, 0.009).rms));
}

TEST(ErrorMetrics, RejectsBadInput) {
  const std::vector<double> t = times(3, 1.0), e = {1, 2};
  EXPECT_THROW(compute_error_metrics(t, e, 1.0), std::invalid_argument);
  EXPECT_THROW(compute_error_metrics(t, t, 0.0), std::invalid_argument);
  EXPECT_THROW(compute_error_metrics({}, {}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
