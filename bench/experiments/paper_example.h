#pragma once
// The paper's example (Section 4), end to end: the pendulum with Coulomb friction under the
// twisting controller, observed by the super-twisting observer from sampled position alone.
//
// Choices where the paper is silent, made to reproduce its Fig. 2 and Fig. 3 (see README):
//  - the observer starts at x̂(0) = (0, 0) while θ(0) = π/4: Fig. 2 starts at e2 = 0 and the
//    estimated velocity in Fig. 3 starts at 0;
//  - the controller is fed the true state (the paper designs observer and controller apart,
//    Remark 1); feedback of the estimate is an option;
//  - the observer's model is the paper's: τ/J − (MgL/2J) sin x1 − (Vs/J) x̂2, with the Coulomb
//    term left to the injection (f+ = 17 covers the friction terms);
//  - sign(0) = 0 in the controller and the observer.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/metrics/error_metrics.h"
#include "bench/registry/estimator_set.h"
#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "stobench/estimators/gain_design.h"
#include "stobench/estimators/super_twisting_observer.h"
#include "stobench/estimators/tuning_rules.h"
#include "stobench/plants/controller_feedback.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/sampled_run.h"

namespace stobench {

enum class ObserverStart { kZero, kMeasuredPosition };

struct PaperExampleConfig {
  double delta = 1e-5;    ///< sampling interval δ [s]
  double duration = 1.5;  ///< [s]
  double alpha = 20.0;    ///< observer gain α
  double lambda = 17.0;   ///< observer gain λ
  double f_plus = 17.0;   ///< the paper's bound on |−(Vs/J) x2 − (Ps/J) sign x2|
  double q = 0.1;         ///< the constant q of condition (5) for the gain check
  ObserverStart observer_start = ObserverStart::kZero;
  ControllerFeedback feedback = ControllerFeedback::kTrueState;
  Discretization discretization = Discretization::kExplicitEuler;  ///< the observer's discrete form
  double injection_time_constant = 0.01;                           ///< τ of the equivalent injection's filter [s]
  double position_band = 1e-6;                                     ///< convergence band for |e1| [rad]
  double velocity_band = 5e-3;                                     ///< convergence band for |e2| [rad/s]
  double accuracy_window_start = 0.5;  ///< max errors "after convergence" are taken over [this, duration]
  TruthIntegratorOptions truth{};
  /// The estimators compared side by side on the same samples (super_twisting with α, λ above;
  /// every other one tuned by its rule from paper_knowledge()).
  std::vector<std::string> estimators = parse_estimator_list("all");

  void validate() const;
  nlohmann::json describe() const;
};

struct PaperExampleRun {
  std::vector<double> t;
  std::vector<Estimate<1>> truth;
  std::vector<Estimate<1>> estimate;
  std::vector<Sample<1>> samples;
  std::vector<double> equivalent_injection;  ///< the observer's filtered injection after each step (≈ ξ)
};

using PaperObserver = SuperTwistingObserver<PlantNominalModel<Pendulum>>;

/// The observer of the paper's example with the config's gains, δ and discretization.
PaperObserver make_paper_observer(const PaperExampleConfig& config);

struct PaperExampleSummary {
  ErrorMetrics position;                      ///< e1 = θ − x̂1
  ErrorMetrics velocity;                      ///< e2 = θ̇ − x̂2
  double max_position_error_in_window = 0.0;  ///< max |e1| over [accuracy_window_start, duration]
  double max_velocity_error_in_window = 0.0;  ///< max |e2| over the same window
  double max_friction_term = 0.0;  ///< max over the run of |(Vs/J) θ̇ + (Ps/J) sign θ̇|: what f+ must bound
  GainCheck gain_check;            ///< condition (5) for (α, λ, f+, q)
  double lambda_infimum = 0.0;     ///< the λ bound of (5) as q → 0: no q in (0,1) admits a smaller λ
};

PaperExampleRun run_paper_example(const PaperExampleConfig& config);

/// What the tuning rules may know of the paper's example: δ, no noise, f+, the bound on |θ̈|
/// ((r1 + r2)/J + MgL/(2J) + f+: input, gravity and friction terms at their largest), and the
/// initial errors (x̂(0) = 0 against θ(0) = π/4; the reference's velocity amplitude, 1 rad/s).
ScenarioKnowledge paper_knowledge(const PaperExampleConfig& config);

/// The paper's example as a study's case (bench/study/case_spec.h): the paper's pendulum and twisting
/// controller, the config's δ, duration, truth integration, feedback, bands and accuracy window (no dwell:
/// converged = in the band to the end), and config.estimators in order, labelled by name, each on the
/// paper's observer model from the observer's start: super_twisting with the config's α, λ, discretization
/// and injection time constant, every other one with its rule's params from paper_knowledge(config).
CaseSpec paper_case(const PaperExampleConfig& config);

/// The estimators of config.estimators side by side on the paper's example: run_cell of paper_case(config),
/// so the paper's table and a study's cell are one computation. In the order named; noise-free, so the
/// cell's seed is immaterial.
std::vector<EstimatorOutcome> compare_estimators(const PaperExampleConfig& config);
/// One row of summary.json's "estimators" table.
nlohmann::json comparison_row_to_json(const EstimatorOutcome& row);
PaperExampleSummary summarize(const PaperExampleConfig& config, const PaperExampleRun& run);
nlohmann::json to_json(const PaperExampleSummary& summary);

}  // namespace stobench
