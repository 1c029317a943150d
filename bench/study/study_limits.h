#pragma once
// What a study would cost, estimated before anything runs, so that a study that cannot finish
// (out of memory, a truth of 1e11 RK4 steps per cell, 1e11 cells) is refused with its numbers
// instead of starting, and the truth simulator never meets a step count it cannot represent.
// The costs are measured on this project's cells (see the .cc); the limits leave wide margins.

#include <string>
#include <vector>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/scenario.h"
#include "stobench/plants/truth_simulator.h"

namespace stobench {

inline constexpr long kMaxCells = 1000000;  ///< grid points × seeds of one study
inline constexpr double kMaxTruthStepsPerSample = TruthIntegratorOptions::kMaxSubsteps;  ///< in one sample interval
inline constexpr double kMaxTruthStepsPerCell = 1e10;  ///< about 50 min of truth per cell

/// The estimated cost of one cell of a case.
struct CellCost {
  double samples = 0;
  double truth_steps_per_sample = 0;  ///< RK4 substeps per sample interval (TruthIntegratorOptions)
  double bytes = 0;                   ///< peak memory while the cell runs
  double seconds = 0;                 ///< on one core of the machines measured
};

CellCost estimate_cell_cost(const CaseSpec& c);

/// Refuses a case whose cells exceed the step limits: a JsonInputError at root's
/// "sampling" with the numbers and what to change.
void check_cell_cost(const CaseSpec& c, const std::string& root);

/// Refuses a study of more than kMaxCells cells (a JsonInputError at root's "seeds").
void check_cell_count(long grid_points, long seeds, const std::string& root);

/// Refuses to run `threads` tasks at once, each of up to replicates_per_task replicates of a grid
/// point (bench/study/study_runner.cc), when their estimated memory exceeds the machine's
/// (std::invalid_argument with the numbers and what to change).
void check_memory(const Scenario& s, const std::vector<CaseSpec>& cases, int threads, int replicates_per_task);

}  // namespace stobench
