#pragma once
// The inputs every step-cost benchmark is fed: samples of the paper's example (Section 4: the
// pendulum with Coulomb friction under the twisting controller), taken after the observer has
// converged, so that each discretization runs in the regime a long study spends its time in.

#include <vector>

#include "stobench/estimators/types.h"

namespace stobench {

/// kStepWindowLength consecutive samples of n coordinates and the true state at the first one
/// (where every benchmark resets its estimator). Coordinate j is the paper's trajectory shifted
/// by j * kCoordinateShift samples, so the coordinates are not in lockstep.
template <int N>
struct StepWindow {
  std::vector<Sample<N>> samples;
  Estimate<N> x0;
};

inline constexpr int kStepWindowLength = 1 << 15;  ///< 0.33 s at the paper's δ = 1e-5 s
inline constexpr int kCoordinateShift = 1024;
inline constexpr long kStepWindowStart = 50000;  ///< t = 0.5 s, after convergence (Fig. 2)

/// Built on first use (one simulation of the paper's example) and shared by every benchmark.
template <int N>
const StepWindow<N>& paper_step_window();

extern template const StepWindow<1>& paper_step_window<1>();
extern template const StepWindow<2>& paper_step_window<2>();
extern template const StepWindow<6>& paper_step_window<6>();
extern template const StepWindow<12>& paper_step_window<12>();

}  // namespace stobench
