#pragma once
// One Monte Carlo cell: a grid point's case simulated with one seed, every estimator run on it,
// and the metrics of each.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bench/metrics/error_metrics.h"
#include "bench/study/case_spec.h"
#include "bench/study/cell_workspace.h"
#include "stobench/plants/stop_request.h"

namespace stobench {

struct EstimatorOutcome {
  std::string label;
  /// The estimator's resolved parameters (estimator_params(): gains, δ, scheme, model), what a rule resolved to;
  /// in the cell files and in each table row.
  nlohmann::json params;
  ErrorMetrics position;  ///< of max_j |q_j − q̂_j|
  ErrorMetrics velocity;  ///< of max_j |q̇_j − q̂̇_j|
  /// max e1, max e2 over [CaseSpec::accuracy_window_start, duration] (the accuracy of Theorem 2), when the case
  /// sets that start; NaN when diverged.
  std::optional<double> max_position_error_in_window;
  std::optional<double> max_velocity_error_in_window;
  /// RMS and max of e1, e2 over CaseSpec::window, when the case sets it; NaN when diverged.
  std::optional<WindowErrors> position_in_window;
  std::optional<WindowErrors> velocity_in_window;
  /// Total variation of q̂̇ over that of q̇, from the velocity convergence time on (the whole run
  /// if it never converged): 1 is a smooth estimate, larger values are chattering.
  double chattering = 0.0;
  long steps = 0;
  /// Samples the estimator rejected as NaN, ±Inf or out of range (estimators/measurement_screen.h).
  long rejected_measurements = 0;
  /// Implicit super-twisting steps without a fixed point, taken semi-implicitly instead
  /// (estimators/super_twisting_observer.h); written to the cell and the table only when > 0.
  long implicit_fallbacks = 0;
  /// The estimate left every scale (bench/metrics/divergence.h): the metrics are then NaN (none), and the
  /// tables say "diverged".
  bool diverged = false;
  double ns_per_step = 0.0;  ///< measured wall-clock cost; not reproducible, kept out of the rows
  /// The lanes of the estimator this one ran in: kReplicateLanes when it stepped with other
  /// replicates (run_replicates; ns_per_step is then the cost per lane), 1 when it ran alone. A fact
  /// of the run, not of the results: kept out of the files.
  int lanes = 1;
};

struct CellResult {
  int grid_index = 0;
  int replicate = 0;
  std::uint64_t seed = 0;
  std::string fingerprint;  ///< of the scenario the cell ran (Scenario::fingerprint), set by the study runner
  std::vector<EstimatorOutcome> estimators;
};

/// The time series of a traced cell, every stride-th sample: t; the truth q, qdot (for a controller fed
/// the estimate, each estimator's own closed loop: LABEL:q, LABEL:qdot); each estimator's LABEL:q_hat,
/// LABEL:qdot_hat (columns of coordinate j get a _j suffix when the plant has more than one).
struct CellTrace {
  int stride = 1;  ///< set by the caller
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};

/// truth_cache (shared by the cells of one study) and workspace (one per thread) are optional:
/// the result is the same without them, only slower (bench/study/cell_workspace.h). With trace, its
/// columns are filled from the run (after the steps, from the estimates every cell keeps). A set
/// stop request ends the cell with RunStopped within StopRequest::kSamplesBetweenChecks samples.
CellResult run_cell(const CaseSpec& spec, int grid_index, int replicate, std::uint64_t seed,
                    TruthCache* truth_cache = nullptr, CellWorkspace* workspace = nullptr, CellTrace* trace = nullptr,
                    const StopRequest& stop = {});

/// The most replicates run_replicates steps together (the lanes of ReplicatedModel,
/// bench/study/replicated_model.h).
inline constexpr int kReplicateLanes = 4;

/// A replicate of a grid point and its seed.
struct ReplicateSeed {
  int replicate = 0;
  std::uint64_t seed = 0;
};

/// Whether run_replicates steps the replicates of a case together: a one-coordinate plant whose
/// truth the replicates share (the controller fed the true state, no sampling jitter, so the seed
/// drives only the sensor).
bool replicates_step_together(const CaseSpec& c);

/// The cells of grid point grid_index for the given replicates, the same as run_cell gives them
/// one by one, bit for bit (tests/bench/study/replicate_batching_test.cc). Where the replicates
/// step together (replicates_step_together, truth_cache given), they run in blocks of up to
/// kReplicateLanes, one lane each: each estimator once on a ReplicatedModel, where its lanes are
/// independent and the sensor accepted every sample of the block. Otherwise each cell runs alone.
/// No traces: a traced cell runs with run_cell.
std::vector<CellResult> run_replicates(const CaseSpec& spec, int grid_index, std::span<const ReplicateSeed> replicates,
                                       TruthCache* truth_cache, CellWorkspace* workspace = nullptr,
                                       const StopRequest& stop = {});

/// Whether the case asks for the window metrics (CaseSpec::accuracy_window_start, CaseSpec::window),
/// which take a cell's error signals whole.
bool has_window_metrics(const CaseSpec& c);

/// Sets out's position and velocity metrics (and its window maxima when the case asks for them) from the
/// errors e1, e2 at the sample times t, with the case's bands and dwell: the metrics of every cell.
void set_error_metrics(const CaseSpec& spec, std::span<const double> t, std::span<const double> e1,
                       std::span<const double> e2, EstimatorOutcome& out);

}  // namespace stobench
