#pragma once
// Gains tuned by optimization: the numeric parameters of one estimator of a scenario, chosen to
// minimize an objective over Monte Carlo cells (every grid point × the training seeds), then
// evaluated on held-out seeds. The tuner knows no estimator: it sets JSON keys of the estimator's
// "params" and calls run_cell, so every estimator of the registry, and every measurement model a
// scenario can name, is tuned the same way.
//
// Objective of one cell, for the chosen metric m of the chosen signal (position or velocity):
//   J = m + time_weight · t_conv        if the signal converged (bench/metrics/error_metrics.h),
//   J = not_converged_penalty           otherwise, or when m is not finite;
// the objective of a set of cells is the median (or mean) of their J. The search is Nelder–Mead
// (bench/tuning/nelder_mead.h) on the logarithms of the parameters, so they stay > 0 and a step is a
// ratio, whatever the parameter's scale. Points whose parameters the estimator rejects are
// infeasible (J = +inf).
//
// The search starts from the estimator's params in the scenario: explicit numbers, or the values
// its tuning rule gives ({"rule": ...}, estimators/tuning_rules.h), so that every estimator can be
// tuned from its documented rule without copying the rule's numbers into the scenario. With no
// keys named, the tuner tunes the estimator's natural parameters (natural_tuning_params).
//
// The tuned-gains file (schema stobench/tuned-gains/v1, docs/gain_tuning.md) holds the
// estimator's whole "params" object with the tuned values (a rule resolved into numbers);
// `stobench run --gains FILE` puts it in place of the params of the estimator with the same label.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "bench/study/scenario.h"
#include "bench/tuning/nelder_mead.h"

namespace stobench {

inline constexpr const char* kTunedGainsSchema = "stobench/tuned-gains/v1";

struct TuneObjective {
  /// velocity_rms, velocity_max, position_rms, position_max, convergence_time (of the velocity)
  /// or chattering (bench/study/cell_runner.h).
  std::string metric = "velocity_rms";
  double time_weight = 0.01;           ///< [metric unit / s], ≥ 0
  double not_converged_penalty = 1e3;  ///< [metric unit], > any converged J
  std::string aggregate = "median";    ///< or "mean"
};

/// The metric names TuneObjective accepts, with one line each.
std::vector<std::pair<std::string, std::string>> tune_metric_catalogue();

/// The keys `stobench tune` tunes when none are named, for each estimator name of the registry
/// (bench/registry/estimator_set.h): the ones that set its bandwidth and damping, or its noise intensities,
/// and no redundant one (docs/gain_tuning.md gives the reason for each). Throws
/// std::invalid_argument for an unknown name.
std::vector<std::string> natural_tuning_params(std::string_view estimator_name);

struct TuneOptions {
  std::string estimator;  ///< the label of the estimator to tune
  /// Keys of its "params" (explicit, or given by its rule), each a number > 0; empty: the natural
  /// parameters of its name.
  std::vector<std::string> params;
  TuneObjective objective;
  int train_seeds = 4;
  int test_seeds = 4;
  /// Train seeds are replicate_seed(seed, r) for r < train_seeds, test seeds the next test_seeds
  /// replicates; the restart simplices are drawn from the same seed.
  std::uint64_t seed = 1;
  NelderMeadOptions search;
  int threads = 0;  ///< cells evaluated in parallel (0: every hardware thread)
};

/// An objective over a set of cells.
struct Evaluation {
  double objective = 0.0;
  int cells = 0;
  int converged = 0;
};

struct TuneResult {
  std::vector<std::string> keys;                   ///< the tuned keys: options.params, or the natural ones
  nlohmann::json start_params;                     ///< the estimator's params as given (numbers or a rule)
  nlohmann::json tuned_params;                     ///< the start point's numbers with the tuned keys replaced
  std::vector<double> start_values, tuned_values;  ///< of keys, in order
  Evaluation train_start, train_tuned, test_start, test_tuned;
  int evaluations = 0;  ///< objective evaluations of the search
  int searches = 0;
  double seconds = 0.0;  ///< wall clock; not reproducible
};

/// The position of the estimator labelled `label` in the scenario's list (throws
/// std::invalid_argument, with a "did you mean", when there is none).
std::size_t estimator_index(const Scenario& scenario, const std::string& label);

/// Checks options against the scenario (throws std::invalid_argument naming the option or the
/// JSON path), then searches.
TuneResult tune_gains(const Scenario& scenario, const TuneOptions& options);

/// The objective of the estimator labelled `label`, with these params, over every grid point ×
/// the given seeds (throws std::invalid_argument when the estimator rejects the params).
Evaluation evaluate_params(const Scenario& scenario, const std::string& label, const nlohmann::json& params,
                           const std::vector<std::uint64_t>& seeds, const TuneObjective& objective, int threads);

/// The tuned-gains document: the result, what produced it, and its provenance.
nlohmann::json tuned_gains_json(const Scenario& scenario, const TuneOptions& options, const TuneResult& result);

/// A scenario document with the gains of a tuned-gains document put in place of the params of the
/// estimator with its label (errors name gains_source and the JSON path).
nlohmann::json apply_tuned_gains(nlohmann::json scenario, const nlohmann::json& gains, const std::string& gains_source);

}  // namespace stobench
