#pragma once
// What the metrics of a run derive from the truth alone, shared by the metrics of all its
// estimators (bench/study/cell_runner.cc): the sample times and the divergence limit
// (bench/metrics/divergence.h). Computed once per grid point when its replicates share the truth
// (bench/study/cell_workspace.h, TruthCache), else once per cell.

#include <cstddef>
#include <vector>

#include "bench/metrics/divergence.h"
#include "stobench/estimators/types.h"

namespace stobench {

struct TruthReference {
  std::vector<double> t;          ///< the sample times
  double divergence_limit = 0.0;  ///< divergence_limit(truth)
};

/// Fills reference from the sample times time(k) and the truth, one of each per sample, reusing
/// the capacity of reference.t (a worker keeps one from cell to cell).
template <int N, class Time>
void compute_truth_reference(Time time, const std::vector<Estimate<N>>& truth, TruthReference& reference) {
  reference.t.resize(truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) reference.t[k] = time(k);
  reference.divergence_limit = divergence_limit(truth);
}

}  // namespace stobench
