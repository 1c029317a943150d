#pragma once
// The metrics of an estimate as they were computed before the one-pass forms
// (bench/metrics/error_metrics_accumulator.h, estimate_metrics.h), one pass per metric, written
// plainly: the reference the one-pass forms must equal bit for bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "bench/metrics/divergence.h"
#include "bench/metrics/error_metrics.h"
#include "stobench/estimators/types.h"

namespace stobench::testing {

/// compute_error_metrics: a backward scan for the last sample outside the band, a pass for the
/// peak, a pass from the convergence index for the max and the sum of squares.
inline ErrorMetrics multi_pass_error_metrics(std::span<const double> t, std::span<const double> abs_error, double band,
                                             double min_dwell) {
  ErrorMetrics m;
  m.band = band;
  m.min_dwell = min_dwell;
  std::size_t first_inside = abs_error.size();
  for (std::size_t k = abs_error.size(); k-- > 0;) {
    if (!(abs_error[k] <= band)) break;
    first_inside = k;
  }
  for (double e : abs_error) m.peak = std::isnan(e) ? e : std::max(m.peak, e);
  if (first_inside == abs_error.size() || t.back() - t[first_inside] < min_dwell) {
    m.max_after_convergence = m.rms_after_convergence = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  m.convergence_time = t[first_inside];
  double sum_sq = 0.0;
  for (std::size_t k = first_inside; k < abs_error.size(); ++k) {
    m.max_after_convergence = std::max(m.max_after_convergence, abs_error[k]);
    sum_sq += abs_error[k] * abs_error[k];
  }
  m.rms_after_convergence = std::sqrt(sum_sq / static_cast<double>(abs_error.size() - first_inside));
  return m;
}

struct MultiPassOutcome {
  bool diverged = false;
  ErrorMetrics position, velocity;
  double chattering = 0.0;
};

/// The cell runner's metrics: the divergence check over the estimates, the arrays e1 and e2, their
/// metrics, then the total variation ratio of each velocity from the sample at the velocity's
/// convergence time (the whole run if it does not converge), averaged over the coordinates.
template <int N>
MultiPassOutcome multi_pass_estimate_metrics(const std::vector<double>& t, const std::vector<Estimate<N>>& truth,
                                             const std::vector<Estimate<N>>& estimates, double position_band,
                                             double velocity_band, double min_dwell) {
  MultiPassOutcome out;
  const double limit = divergence_limit(truth);
  out.diverged = !std::all_of(estimates.begin(), estimates.end(), [limit](const Estimate<N>& x) {
    return (x.q.array().abs() <= limit).all() && (x.qdot.array().abs() <= limit).all();
  });
  if (out.diverged) return out;
  const std::size_t n = truth.size();
  std::vector<double> e1(n), e2(n);
  for (std::size_t k = 0; k < n; ++k) {
    e1[k] = (truth[k].q - estimates[k].q).cwiseAbs().maxCoeff();
    e2[k] = (truth[k].qdot - estimates[k].qdot).cwiseAbs().maxCoeff();
  }
  out.position = multi_pass_error_metrics(t, e1, position_band, min_dwell);
  out.velocity = multi_pass_error_metrics(t, e2, velocity_band, min_dwell);
  std::size_t from = 0;
  if (out.velocity.convergence_time) {
    from = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), *out.velocity.convergence_time) - t.begin());
  }
  double ratio_sum = 0.0;
  for (int j = 0; j < N; ++j) {
    double tv_truth = 0.0, tv_estimate = 0.0;
    for (std::size_t k = from + 1; k < n; ++k) {
      tv_truth += std::abs(truth[k].qdot[j] - truth[k - 1].qdot[j]);
      tv_estimate += std::abs(estimates[k].qdot[j] - estimates[k - 1].qdot[j]);
    }
    if (tv_truth == 0.0) {
      ratio_sum += tv_estimate == 0.0 ? 1.0 : std::numeric_limits<double>::infinity();
    } else {
      ratio_sum += tv_estimate / tv_truth;
    }
  }
  out.chattering = ratio_sum / N;
  return out;
}

/// The same double, bit for bit (NaN included).
inline void expect_same_bits(double expected, double actual, const char* what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(expected), std::bit_cast<std::uint64_t>(actual))
      << what << ": " << expected << " against " << actual;
}

inline void expect_same_metrics(const ErrorMetrics& expected, const ErrorMetrics& actual) {
  expect_same_bits(expected.band, actual.band, "band");
  expect_same_bits(expected.min_dwell, actual.min_dwell, "min_dwell");
  ASSERT_EQ(expected.convergence_time.has_value(), actual.convergence_time.has_value());
  if (expected.convergence_time) expect_same_bits(*expected.convergence_time, *actual.convergence_time, "convergence");
  expect_same_bits(expected.peak, actual.peak, "peak");
  expect_same_bits(expected.max_after_convergence, actual.max_after_convergence, "max after convergence");
  expect_same_bits(expected.rms_after_convergence, actual.rms_after_convergence, "rms after convergence");
}

}  // namespace stobench::testing
