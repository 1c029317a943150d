#pragma once
// When a run's estimate counts as diverged: it is reported as "diverged" in the results tables,
// never as numbers (a metric of an estimate that left every scale says nothing of the estimator).
//
// Criterion: some coordinate of x̂(t_k) is not finite, or exceeds kDivergenceFactor times the
// scale of the truth, 1 + max_k max_j (|q_j(t_k)|, |q̇_j(t_k)|), at some sample. The factor 1e6 is
// far above the legitimate transient of every estimator here (the linear designs' peaking on the
// paper's example is about 2e4 times the truth's scale, docs/estimators.md), and an error that
// grows without bound crosses it within a few of its time constants.

#include <algorithm>
#include <cmath>
#include <vector>

#include "stobench/estimators/types.h"

namespace stobench {

inline constexpr double kDivergenceFactor = 1e6;

/// kDivergenceFactor times the scale of the truth: the bound an estimate must stay within.
template <int N>
double divergence_limit(const std::vector<Estimate<N>>& truth) {
  double scale = 1.0;
  for (const Estimate<N>& x : truth)
    scale = std::max({scale, 1.0 + x.q.cwiseAbs().maxCoeff(), 1.0 + x.qdot.cwiseAbs().maxCoeff()});
  return kDivergenceFactor * scale;
}

/// Whether the estimate x̂(t_k) of one sample is within the limit, divergence_limit of its truth
/// (computed once per truth): NaN fails the comparison, ±Inf exceeds the limit.
template <int N>
bool within_divergence_limit(double limit, const Estimate<N>& x) {
  return (x.q.array().abs() <= limit).all() && (x.qdot.array().abs() <= limit).all();
}

}  // namespace stobench
