#include "bench/study/study_limits.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "bench/io/json_reader.h"

namespace stobench {
namespace {

// Measured (peak RSS and wall time of `stobench run --threads 1` on one cell of 2e6 samples):
// the pendulum (1 coordinate) 228 MB with 1 and with 4 estimators alike, the two-link arm (2
// coordinates) 384 MB: 114 B and 192 B per sample, i.e. 36 B + 78 B per coordinate. The pendulum
// cell at 4 RK4 substeps per sample took 2.29 s: 0.29 µs per substep, everything included.
constexpr double kBytesPerSampleBase = 36;
constexpr double kBytesPerSamplePerCoordinate = 78;
constexpr double kSecondsPerTruthStep = 0.29e-6;

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

std::string gigabytes(double bytes) { return number(bytes / 1e9) + " GB"; }

}  // namespace

CellCost estimate_cell_cost(const CaseSpec& c) {
  CellCost cost;
  const SamplingOptions& s = c.sampling;
  cost.samples = std::floor(s.duration / s.delta) + 1;
  // As the truth integrator counts them, in floating point (no int conversion to overflow).
  cost.truth_steps_per_sample = std::max<double>(s.truth.min_substeps, std::ceil(s.delta / s.truth.max_substep));
  cost.bytes = cost.samples * (kBytesPerSampleBase + kBytesPerSamplePerCoordinate * static_cast<double>(c.q0.size()));
  cost.seconds = cost.samples * cost.truth_steps_per_sample * kSecondsPerTruthStep;
  return cost;
}

void check_cell_cost(const CaseSpec& c, const std::string& root) {
  const CellCost cost = estimate_cell_cost(c);
  const std::string where = root + ".sampling";
  if (!(cost.truth_steps_per_sample <= kMaxTruthStepsPerSample)) {
    throw JsonInputError(where, "truth_max_substep " + number(c.sampling.truth.max_substep) + " makes " +
                                    number(cost.truth_steps_per_sample) + " RK4 steps per sample interval (delta " +
                                    number(c.sampling.delta) + "), more than " + number(kMaxTruthStepsPerSample) +
                                    "; increase truth_max_substep");
  }
  const double steps = cost.samples * cost.truth_steps_per_sample;
  if (!(steps <= kMaxTruthStepsPerCell)) {
    throw JsonInputError(where, number(cost.samples) + " samples × " + number(cost.truth_steps_per_sample) +
                                    " RK4 steps each make " + number(steps) + " truth steps per cell (about " +
                                    number(cost.seconds / 3600) + " h), more than " + number(kMaxTruthStepsPerCell) +
                                    "; increase delta or truth_max_substep, or shorten the duration");
  }
}

void check_cell_count(long grid_points, long seeds, const std::string& root) {
  const double cells = static_cast<double>(grid_points) * static_cast<double>(seeds);
  if (cells > static_cast<double>(kMaxCells)) {
    throw JsonInputError(root + ".seeds", std::to_string(grid_points) + " grid points × " + std::to_string(seeds) +
                                              " seeds make " + number(cells) + " cells, more than " +
                                              std::to_string(kMaxCells) + "; split the study or use fewer seeds");
  }
}

void check_memory(const Scenario& s, const std::vector<CaseSpec>& cases, int threads, int replicates_per_task) {
  CellCost largest;
  for (const CaseSpec& c : cases) {
    CellCost cost = estimate_cell_cost(c);
    // Replicates stepped together keep every lane's samples (kReplicateLanes of them, the block
    // padded) and, for window metrics, each replicate's error signals (run_replicates,
    // bench/study/cell_runner.cc).
    if (replicates_per_task > 1 && replicates_step_together(c)) {
      cost.bytes +=
          cost.samples * static_cast<double>(sizeof(Sample<kReplicateLanes>) +
                                             (has_window_metrics(c) ? replicates_per_task * 2 * sizeof(double) : 0));
    }
    if (cost.bytes > largest.bytes) largest = cost;
  }
  const double needed = largest.bytes * threads;
  const double available =
      static_cast<double>(::sysconf(_SC_PHYS_PAGES)) * static_cast<double>(::sysconf(_SC_PAGESIZE));
  if (needed > available) {
    throw std::invalid_argument(s.name + ": a cell of " + number(largest.samples) + " samples needs about " +
                                gigabytes(largest.bytes) + " (" + number(largest.bytes / largest.samples) +
                                " B per sample), " + std::to_string(threads) + " at once " + gigabytes(needed) +
                                ", more than this machine's " + gigabytes(available) +
                                "; use fewer --threads, a larger sampling.delta or a shorter duration");
  }
}

}  // namespace stobench
