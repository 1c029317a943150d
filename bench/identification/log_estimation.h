#pragma once
// Estimators on a recorded log (`stobench estimate LOG.csv`, docs/identification.md): the log's
// samples (t_k, y_k and its input column as the known force u_k) fed to estimators built exactly as
// `stobench run` builds them, from one case of a scenario (bench/study/case_spec.h): the same
// registry (bench/registry/estimator_set.h), the same nominal model of the case's plant
// (model_of), the same initial estimate, the same step loop, and, against a reference velocity,
// the same metrics (run_on_recorded of bench/study/recorded_run.h, in the cell runner). A log simulated by
// `simulate-log --with-velocity` from a scenario thus gives, against its true velocity, the
// velocity errors `run` reports for that scenario's first replicate.
//
// Without a scenario, log_scenario builds one from the log and an identification file: the
// block of the identified inertia J and Coulomb and viscous levels (a mass_spring of stiffness 0),
// sampled at the log's median step for its duration; super_twisting and levant then take their
// gains and model from the file (bench/identification/identification_source.h), every other
// estimator its tuning rule (estimators/tuning_rules.h) with the file's f+, largest |q̈| and the
// robust σ of its position residuals (or a given σ) as the noise level. The identified offset c is a known force:
// those estimators see u − c.
//
// Metrics against a reference velocity v (the log's qdot column, or a non-causal reference such as
// zero_phase_reference_velocity), over a window [t0, t1] of the log:
//   rms, max      of max_j |v_j − q̂̇_j| over the window;
//   lag           the shift s (in seconds, positive when the estimate is late) that maximizes the
//                 correlation coefficient of q̂̇_k and v_{k−s} over the window (on the samples where
//                 both are), |s| ≤ max_lag;
//   chattering    the total variation of q̂̇ over that of v in the window (1: as smooth as v).
// The largest coordinate's lag, the mean chattering of the coordinates.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/identification/identification_source.h"
#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/recorded_run.h"
#include "identification/log_csv.h"

namespace stobench {

/// The scenario document of a log without one (see above); names are estimator names; noise_std, when
/// given, is the rules' noise level instead of the fit's residual σ (which on a real machine holds the
/// model's error too: an encoder's own noise is its resolution Δ/√12). Throws std::invalid_argument
/// naming the estimator and what to give when the file lacks a value it needs.
nlohmann::json log_scenario(const MotionLog& log, const std::vector<std::string>& names, const IdentifiedModel& model,
                            std::optional<double> noise_std = std::nullopt);

/// The non-causal reference velocity of each joint: the position filtered forward and backward by a
/// Butterworth low-pass of `order` and `cutoff` [Hz] (identification/zero_phase_filter.h), then
/// central differences (one-sided at the ends), the pipeline of inverse-dynamics identification.
std::vector<std::vector<double>> zero_phase_reference_velocity(const MotionLog& log, double cutoff, int order);

struct LogEstimationOptions {
  /// The labels of the case's estimators to run, in this order; empty: all of them.
  std::vector<std::string> labels;
  /// Subtracted from each joint's input before the estimators see it (the identified offset c).
  std::vector<double> input_offset;
  /// [t0, t1] of the reference metrics; none: from 10 % of the log's duration to its end.
  std::optional<std::pair<double, double>> window;
  double max_lag = 0.1;  ///< [s], the largest shift the lag search tries
};

/// The reference metrics of one estimator over the window.
struct ReferenceMetrics {
  double window_start = 0.0, window_end = 0.0;
  double rms = 0.0, max = 0.0;
  double lag = 0.0;  ///< [s]
  double chattering = 0.0;
};

/// One estimator's run over the log; per joint j, sample k.
struct LogEstimatorRun {
  std::string label;
  std::string name;
  nlohmann::json params;  ///< the parameters it was built with (after a rule or an identification)
  std::vector<std::vector<double>> q_hat, qdot_hat;
  /// ξ̂, the acceleration the estimator's model leaves out as it estimates it [position/s²]: the
  /// super-twisting observer's equivalent injection, the EKF's friction state as −c s_w(q̂̇);
  /// empty for the others.
  std::vector<std::vector<double>> unknown_acceleration_hat;
  /// Against the reference, when there is one: run's metrics (its velocity errors with the case's band;
  /// its position errors against the measured y) and those of the window.
  std::optional<EstimatorOutcome> outcome;
  std::optional<ReferenceMetrics> reference;
  long steps = 0;
  long rejected_measurements = 0;
  double ns_per_step = 0.0;  ///< wall clock, not reproducible
};

/// Runs the estimators of the case c on the log's samples (the log must have the plant's joint
/// count and, within 1e-6, the case's sampling step); reference_velocity[j][k] may be null.
/// Errors are std::invalid_argument (JsonInputError at the estimator's JSON path) naming the place.
std::vector<LogEstimatorRun> estimate_on_log(const CaseSpec& c, const MotionLog& log,
                                             const std::vector<std::vector<double>>* reference_velocity,
                                             const LogEstimationOptions& options);

nlohmann::json to_json(const ReferenceMetrics& m);

}  // namespace stobench
