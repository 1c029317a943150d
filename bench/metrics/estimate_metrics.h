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

/// The one pass, fed sample by sample (k = 0, 1, ... in order), so that a caller stepping an
/// estimator can hand it each estimate as it comes and keep none (bench/study/cell_runner.cc, the
/// replicates stepped together).
template <int N>
class EstimateMetricsPass {
 public:
  explicit EstimateMetricsPass(const ErrorBands& bands)
      : bands_(bands), position_(bands.position), velocity_(bands.velocity) {}

  /// Adds sample k: the truth and the estimate at t_k; limit is the truth's divergence limit.
  void add(const Estimate<N>& truth, const Estimate<N>& estimate, double limit) {
    within_limit_ &= within_divergence_limit(limit, estimate);
    position_.add(position_error(truth, estimate));
    velocity_.add(velocity_error(truth, estimate));
    if (samples_++ > 0) {
      const bool since = samples_ - 1 > velocity_.first_inside();
      for (int j = 0; j < N; ++j) {
        const double truth_step = std::abs(truth.qdot[j] - previous_truth_[j]);
        const double estimate_step = std::abs(estimate.qdot[j] - previous_estimate_[j]);
        estimate_variation_[j] += estimate_step;
        truth_variation_since_[j] = since ? truth_variation_since_[j] + truth_step : 0.0;
        estimate_variation_since_[j] = since ? estimate_variation_since_[j] + estimate_step : 0.0;
      }
    }
    for (int j = 0; j < N; ++j) {
      previous_truth_[j] = truth.qdot[j];
      previous_estimate_[j] = estimate.qdot[j];
    }
  }

  /// The metrics of the samples added, with reference the TruthReference of their truth.
  EstimateMetrics metrics(const TruthReference& reference) const {
    EstimateMetrics m;
    m.diverged = !within_limit_;
    if (m.diverged) return m;
    m.position = position_.metrics(reference.t, bands_.min_dwell);
    m.velocity = velocity_.metrics(reference.t, bands_.min_dwell);
    const bool converged = m.velocity.convergence_time.has_value();
    double ratio_sum = 0.0;
    for (int j = 0; j < N; ++j) {
      ratio_sum += converged ? variation_ratio(truth_variation_since_[j], estimate_variation_since_[j])
                             : variation_ratio(reference.velocity_variation[j], estimate_variation_[j]);
    }
    m.chattering = ratio_sum / N;
    return m;
  }

 private:
  ErrorBands bands_;
  ErrorMetricsAccumulator position_, velocity_;
  bool within_limit_ = true;
  std::size_t samples_ = 0;
  std::array<double, N> previous_truth_{};            // q̇_j at the previous sample
  std::array<double, N> previous_estimate_{};         // q̂̇_j at the previous sample
  std::array<double, N> estimate_variation_{};        // of q̂̇_j from sample 0
  std::array<double, N> truth_variation_since_{};     // of q̇_j from the velocity's first sample inside so far
  std::array<double, N> estimate_variation_since_{};  // of q̂̇_j from there
};

/// The metrics of the estimates against the truth (one of each per sample of reference.t),
/// with reference the TruthReference of that truth.
template <int N>
EstimateMetrics estimate_metrics(const TruthReference& reference, const std::vector<Estimate<N>>& truth,
                                 const std::vector<Estimate<N>>& estimates, const ErrorBands& bands) {
  EstimateMetricsPass<N> pass(bands);
  for (std::size_t k = 0; k < truth.size(); ++k) pass.add(truth[k], estimates[k], reference.divergence_limit);
  return pass.metrics(reference);
}

}  // namespace stobench
