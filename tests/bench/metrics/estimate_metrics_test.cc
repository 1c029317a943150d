#include "bench/metrics/estimate_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "tests/bench/metrics/multi_pass_metrics.h"

namespace stobench {
namespace {

using testing::expect_same_bits;
using testing::expect_same_metrics;

/// A run of n samples 1 ms apart: the truth q_j = sin(1.3 t + j), q̇_j its derivative; the estimate
/// the truth plus errors that decay while they oscillate, so that they leave and enter the bands
/// of the tests many times (e1 about 1.5 s into the run for the band 5e-3, e2 about 1.8 s for
/// 0.05), and a velocity chattering of 1e-4.
template <int N>
struct EstimatedRun {
  std::vector<double> t;
  std::vector<Estimate<N>> truth, estimates;
};

template <int N>
EstimatedRun<N> decaying_run(std::size_t n) {
  EstimatedRun<N> r;
  r.t.resize(n);
  r.truth.resize(n);
  r.estimates.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    r.t[k] = t;
    for (int j = 0; j < N; ++j) {
      r.truth[k].q[j] = std::sin(1.3 * t + j);
      r.truth[k].qdot[j] = 1.3 * std::cos(1.3 * t + j);
      r.estimates[k].q[j] = r.truth[k].q[j] + 0.5 * std::exp(-3.0 * t) * std::sin(40.0 * t + j);
      r.estimates[k].qdot[j] =
          r.truth[k].qdot[j] + 2.0 * std::exp(-2.0 * t) * std::cos(35.0 * t + 0.7 * j) + 1e-4 * std::sin(7.3 * k);
    }
  }
  return r;
}

/// estimate_metrics of the run against the multi-pass form, bit for bit.
template <int N>
void expect_multi_pass_metrics(const EstimatedRun<N>& r, const ErrorBands& bands) {
  TruthReference reference;
  compute_truth_reference<N>([&](std::size_t k) { return r.t[k]; }, r.truth, reference);
  const EstimateMetrics one_pass = estimate_metrics<N>(reference, r.truth, r.estimates, bands);
  const testing::MultiPassOutcome multi_pass = testing::multi_pass_estimate_metrics<N>(
      r.t, r.truth, r.estimates, bands.position, bands.velocity, bands.min_dwell);
  ASSERT_EQ(one_pass.diverged, multi_pass.diverged);
  if (multi_pass.diverged) return;
  expect_same_metrics(multi_pass.position, one_pass.position);
  expect_same_metrics(multi_pass.velocity, one_pass.velocity);
  expect_same_bits(multi_pass.chattering, one_pass.chattering, "chattering");
}

template <int N>
void expect_multi_pass_metrics_on_every_case() {
  const EstimatedRun<N> run = decaying_run<N>(2000);
  // Both errors converge after leaving and entering their bands many times.
  expect_multi_pass_metrics(run, {.position = 5e-3, .velocity = 0.05, .min_dwell = 0.0});
  expect_multi_pass_metrics(run, {.position = 5e-3, .velocity = 0.05, .min_dwell = 0.1});
  // Converged, but not for the dwell time: no convergence, the variations of the whole run.
  expect_multi_pass_metrics(run, {.position = 5e-3, .velocity = 0.05, .min_dwell = 0.5});
  // Never in the velocity band.
  expect_multi_pass_metrics(run, {.position = 5e-3, .velocity = 1e-9, .min_dwell = 0.0});
  // Inside from the first sample on, and inside at the last sample only.
  expect_multi_pass_metrics(run, {.position = 10.0, .velocity = 10.0, .min_dwell = 0.0});
  EstimatedRun<N> last_inside = run;
  last_inside.estimates.back() = last_inside.truth.back();
  expect_multi_pass_metrics(last_inside, {.position = 1e-9, .velocity = 1e-9, .min_dwell = 0.0});
  // A NaN in the truth's velocity: e2 is NaN there (outside the band, a NaN peak), the estimate has
  // not diverged, and the whole run's variations are NaN.
  EstimatedRun<N> nan_truth = run;
  nan_truth.truth[700].qdot[N - 1] = std::numeric_limits<double>::quiet_NaN();
  expect_multi_pass_metrics(nan_truth, {.position = 5e-3, .velocity = 0.05, .min_dwell = 0.0});
  expect_multi_pass_metrics(nan_truth, {.position = 5e-3, .velocity = 1e-9, .min_dwell = 0.0});
  // Runs of one and two samples.
  for (std::size_t n : {1, 2}) {
    expect_multi_pass_metrics(decaying_run<N>(n), {.position = 10.0, .velocity = 10.0, .min_dwell = 0.0});
    expect_multi_pass_metrics(decaying_run<N>(n), {.position = 1e-9, .velocity = 1e-9, .min_dwell = 0.0});
  }
}

TEST(EstimateMetrics, AreTheMultiPassMetricsBitForBitOnOneCoordinate) { expect_multi_pass_metrics_on_every_case<1>(); }

TEST(EstimateMetrics, AreTheMultiPassMetricsBitForBitOnTwoCoordinates) { expect_multi_pass_metrics_on_every_case<2>(); }

TEST(EstimateMetrics, AnEstimateBeyondTheLimitAtOneSampleHasDiverged) {
  const EstimatedRun<2> run = decaying_run<2>(100);
  TruthReference reference;
  compute_truth_reference<2>([&](std::size_t k) { return run.t[k]; }, run.truth, reference);
  const ErrorBands bands{.position = 5e-3, .velocity = 0.05, .min_dwell = 0.0};
  const double limit = reference.divergence_limit;
  for (double value : {-limit, -std::nextafter(limit, 2 * limit), std::numeric_limits<double>::quiet_NaN()}) {
    EstimatedRun<2> r = run;
    r.estimates[60].qdot[1] = value;
    EXPECT_EQ(estimate_metrics<2>(reference, r.truth, r.estimates, bands).diverged, value != -limit) << value;
  }
}

}  // namespace
}  // namespace stobench
