#include "bench/tuning/gain_tuner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "bench/io/json_reader.h"
#include "bench/io/provenance.h"
#include "bench/metrics/statistics.h"
#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names = {"velocity_rms", "velocity_max",     "position_rms",
                                                 "position_max", "convergence_time", "chattering"};
  return names;
}

void check_objective(const TuneObjective& o) {
  const std::vector<std::string>& names = metric_names();
  if (std::find(names.begin(), names.end(), o.metric) == names.end()) {
    std::string message = "--metric \"" + o.metric + "\" is not a metric";
    if (auto near = closest_match(o.metric, names)) message += " (did you mean \"" + *near + "\"?)";
    throw std::invalid_argument(message +
                                "; expected one of velocity_rms, velocity_max, position_rms, position_max, "
                                "convergence_time, chattering");
  }
  if (o.aggregate != "median" && o.aggregate != "mean") {
    throw std::invalid_argument("--aggregate \"" + o.aggregate + "\": expected median or mean");
  }
  require_non_negative(o.time_weight, "--time-weight");
  require_positive(o.not_converged_penalty, "--not-converged-penalty");
}

/// J of one cell (see gain_tuner.h), or nothing when its signal did not converge or the metric is
/// not finite (e.g. a chattering ratio over a truth that never moves): never a good value.
std::optional<double> cell_objective(const EstimatorOutcome& e, const TuneObjective& o) {
  const bool position = o.metric.rfind("position", 0) == 0;
  const ErrorMetrics& m = position ? e.position : e.velocity;
  if (!m.convergence_time) return std::nullopt;
  double value = *m.convergence_time;
  if (o.metric.ends_with("_rms")) value = m.rms_after_convergence;
  if (o.metric.ends_with("_max")) value = m.max_after_convergence;
  if (o.metric == "chattering") value = e.chattering;
  if (!std::isfinite(value)) return std::nullopt;
  return value + o.time_weight * *m.convergence_time;
}

/// Runs fn(i) for i < count on `threads` threads (0: every hardware thread); rethrows the first
/// exception.
template <class Fn>
void parallel_for(std::size_t count, int threads, Fn fn) {
  std::size_t workers =
      threads > 0 ? static_cast<std::size_t>(threads) : std::max(1u, std::thread::hardware_concurrency());
  workers = std::min(workers, count);
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  const auto work = [&] {
    for (std::size_t i; (i = next++) < count;) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard lock(error_mutex);
        if (!error) error = std::current_exception();
        next = count;
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

std::vector<std::uint64_t> seed_range(std::uint64_t base, int from, int count) {
  std::vector<std::uint64_t> seeds;
  for (int r = from; r < from + count; ++r) seeds.push_back(replicate_seed(base, r));
  return seeds;
}

nlohmann::json with_values(nlohmann::json params, const std::vector<std::string>& keys,
                           const std::vector<double>& values) {
  for (std::size_t i = 0; i < keys.size(); ++i) params[keys[i]] = values[i];
  return params;
}

nlohmann::json to_json(const Evaluation& e) {
  return {{"objective", e.objective}, {"cells", e.cells}, {"converged", e.converged}};
}

nlohmann::json named_values(const std::vector<std::string>& keys, const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::object();
  for (std::size_t i = 0; i < keys.size(); ++i) out[keys[i]] = values[i];
  return out;
}

}  // namespace

std::vector<std::pair<std::string, std::string>> tune_metric_catalogue() {
  return {{"velocity_rms", "RMS velocity error from its convergence time on"},
          {"velocity_max", "largest velocity error from its convergence time on"},
          {"position_rms", "RMS position error from its convergence time on"},
          {"position_max", "largest position error from its convergence time on"},
          {"convergence_time", "velocity convergence time"},
          {"chattering", "total variation of the velocity estimate over the truth's, after convergence"}};
}

std::size_t estimator_index(const Scenario& s, const std::string& label) {
  const auto it = std::find(s.estimator_labels.begin(), s.estimator_labels.end(), label);
  if (it == s.estimator_labels.end()) {
    std::string message = "scenario \"" + s.name + "\" has no estimator labelled \"" + label + "\"";
    if (auto near = closest_match(label, s.estimator_labels)) message += " (did you mean \"" + *near + "\"?)";
    throw std::invalid_argument(message);
  }
  return static_cast<std::size_t>(it - s.estimator_labels.begin());
}

std::vector<std::string> natural_tuning_params(std::string_view name) {
  // Each list sets what the estimator's error dynamics depend on, once (docs/gain_tuning.md).
  if (name == "super_twisting") return {"alpha", "lambda"};  // eq. (4); the discretization is a choice, not a number
  // The registry derives λ = 1.5 √L and α = 1.1 L from L (Levant 1998): L is its one parameter.
  if (name == "levant") return {"lipschitz_bound"};
  if (name == "luenberger") return {"omega_n", "zeta"};
  // The error poles are the roots of ε² s² + a1 ε s + a2: only a1/ε and a2/ε² matter, a2 stays 1.
  if (name == "high_gain") return {"a1", "epsilon"};
  // The covariance P0 is fixed (the initial uncertainty is known), so q and r both shape the gain.
  if (name == "ekf") return {"acceleration_density", "measurement_variance"};
  if (name == "ekf_friction") return {"acceleration_density", "measurement_variance", "friction_walk_density"};
  // The steady-state gain depends on q/r alone: r stays the sensor's variance.
  if (name == "kalman" || name == "kalman_ca") return {"noise_density"};
  throw std::invalid_argument("natural_tuning_params: no natural parameters for estimator \"" + std::string(name) +
                              "\"; name them with --params");
}

Evaluation evaluate_params(const Scenario& scenario, const std::string& label, const nlohmann::json& params,
                           const std::vector<std::uint64_t>& seeds, const TuneObjective& objective, int threads) {
  check_objective(objective);
  const std::size_t index = estimator_index(scenario, label);
  // Each grid point with this estimator alone, at these params: the others would not change its
  // metrics (they see the same samples), only cost time.
  std::vector<CaseSpec> cases;
  for (std::size_t g = 0; g < scenario.grid.size(); ++g) {
    nlohmann::json point = scenario.grid[g].scenario;
    nlohmann::json estimator = point["estimators"][index];
    estimator["params"] = params;
    point["estimators"] = nlohmann::json::array({estimator});
    cases.push_back(
        parse_case(point, scenario.name + " (grid point " + std::to_string(g) + ", estimator " + label + "): $"));
    check_case(cases.back());
  }
  const std::size_t n = cases.size() * seeds.size();
  std::vector<double> costs(n);
  std::vector<char> converged(n);
  parallel_for(n, threads, [&](std::size_t i) {
    const std::size_t g = i / seeds.size(), r = i % seeds.size();
    const CellResult cell = run_cell(cases[g], static_cast<int>(g), static_cast<int>(r), seeds[r]);
    const std::optional<double> j = cell_objective(cell.estimators.front(), objective);
    costs[i] = j.value_or(objective.not_converged_penalty);
    converged[i] = j.has_value();
  });
  Evaluation e;
  e.cells = static_cast<int>(n);
  e.converged = static_cast<int>(std::count(converged.begin(), converged.end(), 1));
  const Summary summary = summarize_values(costs);
  e.objective = objective.aggregate == "mean" ? summary.mean : summary.median;
  return e;
}

TuneResult tune_gains(const Scenario& scenario, const TuneOptions& options) {
  const auto start_clock = std::chrono::steady_clock::now();
  check_objective(options.objective);
  if (options.train_seeds < 1)
    throw std::invalid_argument("--train-seeds = " + std::to_string(options.train_seeds) + "; expected >= 1");
  if (options.test_seeds < 1)
    throw std::invalid_argument("--test-seeds = " + std::to_string(options.test_seeds) + "; expected >= 1");
  const std::size_t index = estimator_index(scenario, options.estimator);
  const nlohmann::json& entry = scenario.grid.front().scenario["estimators"][index];
  TuneResult result;
  result.keys = options.params.empty() ? natural_tuning_params(entry["name"].get<std::string>()) : options.params;
  result.start_params = entry.contains("params") ? entry["params"] : nlohmann::json::object();
  const bool by_rule = result.start_params.is_object() && result.start_params.contains("rule");
  const std::string params_prefix = "estimators[" + std::to_string(index) + "].params.";
  for (const auto& [path, value] : scenario.grid.front().overrides) {
    if (!path.starts_with(params_prefix)) continue;
    const std::string key = path.substr(params_prefix.size());
    // A rule's inputs are replaced by the tuned numbers too: one set of gains for the whole grid.
    if (by_rule || std::find(result.keys.begin(), result.keys.end(), key) != result.keys.end()) {
      throw std::invalid_argument("the scenario sweeps " + path + ", which tuning " + options.estimator +
                                  " would replace; tune it or sweep it, not both");
    }
  }
  // The numbers the search starts from: the params as given, or what the rule makes of them at
  // the first grid point (parse_case resolves rules).
  const nlohmann::json numbers =
      parse_case(scenario.grid.front().scenario, scenario.name + ": $").estimators[index].params;
  const std::string params_path = scenario.name + ": $.estimators[" + std::to_string(index) + "].params";
  std::vector<double> x0;
  for (const std::string& key : result.keys) {
    const std::string path = params_path + "." + key;
    if (!numbers.contains(key)) {
      std::string known;
      for (const auto& [k, v] : numbers.items()) known += (known.empty() ? "" : ", ") + k;
      throw JsonInputError(path, std::string(by_rule ? "not given by the rule" : "missing") +
                                     "; the tuned parameter \"" + key + "\" needs a starting value (" +
                                     entry["name"].get<std::string>() + " has " + known + ")");
    }
    const double v = read_number(numbers[key], path);
    if (!(v > 0))
      throw JsonInputError(path, "expected a number > 0 to tune on a log scale, got " + json_snippet(numbers[key]));
    result.start_values.push_back(v);
    x0.push_back(std::log(v));
  }
  const std::vector<std::uint64_t> train = seed_range(options.seed, 0, options.train_seeds);
  const std::vector<std::uint64_t> test = seed_range(options.seed, options.train_seeds, options.test_seeds);
  // The starting point must be valid: an error there is the user's, not an infeasible trial.
  result.train_start =
      evaluate_params(scenario, options.estimator, result.start_params, train, options.objective, options.threads);

  const auto values_of = [](const std::vector<double>& x) {
    std::vector<double> v;
    for (double xi : x) v.push_back(std::exp(xi));
    return v;
  };
  const auto f = [&](const std::vector<double>& x) {
    try {
      return evaluate_params(scenario, options.estimator, with_values(numbers, result.keys, values_of(x)), train,
                             options.objective, options.threads)
          .objective;
    } catch (const std::invalid_argument&) {
      return std::numeric_limits<double>::infinity();  // parameters the estimator rejects
    }
  };
  NelderMeadOptions search = options.search;
  search.seed = options.seed;
  const NelderMeadResult best = minimize_nelder_mead(f, x0, search);
  result.evaluations = best.evaluations;
  result.searches = best.searches;
  result.tuned_values = values_of(best.x);
  result.tuned_params = with_values(numbers, result.keys, result.tuned_values);
  result.train_tuned =
      evaluate_params(scenario, options.estimator, result.tuned_params, train, options.objective, options.threads);
  result.test_start =
      evaluate_params(scenario, options.estimator, result.start_params, test, options.objective, options.threads);
  result.test_tuned =
      evaluate_params(scenario, options.estimator, result.tuned_params, test, options.objective, options.threads);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_clock).count();
  return result;
}

nlohmann::json tuned_gains_json(const Scenario& scenario, const TuneOptions& options, const TuneResult& result) {
  const NelderMeadOptions& s = options.search;
  return {{"schema", kTunedGainsSchema},
          {"scenario", scenario.name},
          {"estimator", options.estimator},
          {"params", result.tuned_params},
          {"tuned", named_values(result.keys, result.tuned_values)},
          {"start", named_values(result.keys, result.start_values)},
          {"start_params", result.start_params},
          {"objective",
           {{"metric", options.objective.metric},
            {"time_weight", options.objective.time_weight},
            {"not_converged_penalty", options.objective.not_converged_penalty},
            {"aggregate", options.objective.aggregate}}},
          {"seeds", {{"base", options.seed}, {"train", options.train_seeds}, {"test", options.test_seeds}}},
          {"search",
           {{"method", "nelder_mead_log"},
            {"initial_step", s.initial_step},
            {"max_evaluations", s.max_evaluations},
            {"restarts", s.restarts},
            {"x_tolerance", s.x_tolerance},
            {"evaluations", result.evaluations},
            {"searches", result.searches}}},
          {"train", {{"start", to_json(result.train_start)}, {"tuned", to_json(result.train_tuned)}}},
          {"test", {{"start", to_json(result.test_start)}, {"tuned", to_json(result.test_tuned)}}},
          {"timing", {{"seconds", result.seconds}, {"threads", options.threads}}},
          {"provenance", provenance_json()}};
}

nlohmann::json apply_tuned_gains(nlohmann::json scenario, const nlohmann::json& gains,
                                 const std::string& gains_source) {
  JsonObjectReader r(gains, gains_source + ": $");
  const std::string schema = r.string("schema");
  if (schema != kTunedGainsSchema) {
    throw JsonInputError(r.child_path("schema"),
                         "expected \"" + std::string(kTunedGainsSchema) + "\", got \"" + schema + "\"");
  }
  const std::string label = r.string("estimator");
  const nlohmann::json& params = r.required("params");
  if (!params.is_object()) throw JsonInputError(r.child_path("params"), "expected an object of the estimator's params");
  // What produced the gains: kept for the reader, not needed to apply them.
  for (const char* key : {"scenario", "tuned", "start", "start_params", "objective", "seeds", "search", "train", "test",
                          "timing", "provenance"}) {
    r.optional(key);
  }
  r.finish();
  nlohmann::json* list = scenario.contains("estimators") ? &scenario["estimators"] : nullptr;
  std::vector<std::string> labels;
  if (list && list->is_array()) {
    for (nlohmann::json& e : *list) {
      if (!e.is_object()) continue;
      const nlohmann::json& l = e.contains("label") ? e["label"] : e.contains("name") ? e["name"] : nlohmann::json();
      if (!l.is_string()) continue;
      if (l.get<std::string>() == label) {
        e["params"] = params;
        return scenario;
      }
      labels.push_back(l.get<std::string>());
    }
  }
  std::string message = "the scenario has no estimator labelled \"" + label + "\"";
  if (auto near = closest_match(label, labels)) message += " (did you mean \"" + *near + "\"?)";
  throw JsonInputError(r.child_path("estimator"), message);
}

}  // namespace stobench
