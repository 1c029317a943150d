#pragma once
// What the metrics of a run derive from the truth alone, shared by the metrics of all its
// estimators (estimate_metrics.h): the sample times, the divergence limit (divergence.h) and the
// total variation of each true velocity over the whole run (total_variation.h). Computed once per
// grid point when its replicates share the truth (bench/study/cell_workspace.h, TruthCache), else
// once per cell.

#include <cstddef>
#include <vector>

#include "bench/metrics/divergence.h"
#include "bench/metrics/total_variation.h"
#include "stobench/estimators/types.h"

namespace stobench {

struct TruthReference {
  std::vector<double> t;                   ///< the sample times
  double divergence_limit = 0.0;           ///< divergence_limit(truth)
  std::vector<double> velocity_variation;  ///< per coordinate j, the total variation of q̇_j from sample 0
};

/// Fills reference from the sample times time(k) and the truth, one of each per sample, reusing
/// the capacity of reference.t (a worker keeps one from cell to cell).
template <int N, class Time>
void compute_truth_reference(Time time, const std::vector<Estimate<N>>& truth, TruthReference& reference) {
  reference.t.resize(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) reference.t[k] = time(k);
  reference.divergence_limit = divergence_limit(truth);
  reference.velocity_variation.resize(N);
  for (int j = 0; j < N; ++j) {
    reference.velocity_variation[j] = total_variation(truth.size(), [&](std::size_t k) { return truth[k].qdot[j]; });
  }
}

}  // namespace stobench
