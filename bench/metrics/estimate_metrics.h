#pragma once
// The metrics of an estimate x̂(t_k) against its truth x(t_k), all in one pass over the samples
// (the metrics of every study cell, bench/study/cell_runner.cc):
//   - whether the estimate diverged (divergence.h);
//   - the ErrorMetrics of e1(t_k) = max_j |q_j − q̂_j| and e2(t_k) = max_j |q̇_j − q̂̇_j|
//     (error_metrics_accumulator.h);
//   - the chattering: the mean over the coordinates j of the variation ratio of q̂̇_j against q̇_j
//     (total_variation.h) from the velocity's convergence index on, over the whole run when the
//     velocity does not converge.
// Every sum is the one a pass per metric computes, the same operations on the same values in index
// order (tests/bench/metrics/estimate_metrics_test.cc holds those passes): one pass reads the truth
// and the estimate once and leaves no error signal in memory, and its independent sums overlap in
// the processor, where a pass per metric waits on each sum's additions in turn. The variations
// from the convergence index restart from zero at every sample up to the velocity's first sample
// inside its band so far, as the accumulator's sums do. The sample times strictly increase (k δ, or
// a log's times, which its reader checks), so the convergence index is the first sample at the
// convergence time.

#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "bench/metrics/divergence.h"
#include "bench/metrics/error_metrics.h"
#include "bench/metrics/error_metrics_accumulator.h"
#include "bench/metrics/total_variation.h"
#include "bench/metrics/truth_reference.h"
#include "stobench/estimators/types.h"

namespace stobench {

/// The convergence bands of e1 and e2 and the time an error must then stay in its band (ErrorMetrics).
struct ErrorBands {
  double position = 0.0;
  double velocity = 0.0;
  double min_dwell = 0.0;
};

struct EstimateMetrics {
  bool diverged = false;  ///< the estimate left the divergence limit; the other fields are then unset
  ErrorMetrics position;  ///< of e1
  ErrorMetrics velocity;  ///< of e2
  double chattering = 0.0;
};

/// e1 of one sample: max_j |q_j − q̂_j|, the infinity norm of Theorem 2.
template <int N>
double position_error(const Estimate<N>& truth, const Estimate<N>& estimate) {
  return (truth.q - estimate.q).cwiseAbs().maxCoeff();
}

/// e2 of one sample: max_j |q̇_j − q̂̇_j|.
template <int N>
double velocity_error(const Estimate<N>& truth, const Estimate<N>& estimate) {
  return (truth.qdot - estimate.qdot).cwiseAbs().maxCoeff();
}

/// The metrics of the estimates against the truth (one of each per sample of reference.t),
/// with reference the TruthReference of that truth.
template <int N>
EstimateMetrics estimate_metrics(const TruthReference& reference, const std::vector<Estimate<N>>& truth,
                                 const std::vector<Estimate<N>>& estimates, const ErrorBands& bands) {
  const std::size_t n = truth.size();
  ErrorMetricsAccumulator position(bands.position), velocity(bands.velocity);
  bool within_limit = true;
  std::array<double, N> estimate_variation{};        // of q̂̇_j from sample 0
  std::array<double, N> truth_variation_since{};     // of q̇_j from the velocity's first sample inside so far
  std::array<double, N> estimate_variation_since{};  // of q̂̇_j from there
  const auto add_errors = [&](std::size_t k) {
    within_limit &= within_divergence_limit(reference.divergence_limit, estimates[k]);
    position.add(position_error(truth[k], estimates[k]));
    velocity.add(velocity_error(truth[k], estimates[k]));
  };
  if (n > 0) add_errors(0);
  for (std::size_t k = 1; k < n; ++k) {
    add_errors(k);
    const bool since = k > velocity.first_inside();
    for (int j = 0; j < N; ++j) {
      const double truth_step = std::abs(truth[k].qdot[j] - truth[k - 1].qdot[j]);
      const double estimate_step = std::abs(estimates[k].qdot[j] - estimates[k - 1].qdot[j]);
      estimate_variation[j] += estimate_step;
      truth_variation_since[j] = since ? truth_variation_since[j] + truth_step : 0.0;
      estimate_variation_since[j] = since ? estimate_variation_since[j] + estimate_step : 0.0;
    }
  }
  EstimateMetrics m;
  m.diverged = !within_limit;
  if (m.diverged) return m;
  m.position = position.metrics(reference.t, bands.min_dwell);
  m.velocity = velocity.metrics(reference.t, bands.min_dwell);
  const bool converged = m.velocity.convergence_time.has_value();
  double ratio_sum = 0.0;
  for (int j = 0; j < N; ++j) {
    ratio_sum += converged ? variation_ratio(truth_variation_since[j], estimate_variation_since[j])
                           : variation_ratio(reference.velocity_variation[j], estimate_variation[j]);
  }
  m.chattering = ratio_sum / N;
  return m;
}

}  // namespace stobench
