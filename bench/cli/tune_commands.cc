// stobench tune: estimators' parameters chosen by optimization over a scenario's training seeds,
// evaluated on held-out seeds, written as one tuned-gains file per estimator for
// `stobench run --gains` (bench/tuning/gain_tuner.h, docs/gain_tuning.md).

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/io/provenance.h"
#include "bench/tuning/gain_tuner.h"

namespace stobench {
namespace {

struct TuneCommand {
  std::string scenario;
  std::vector<std::string> labels;  ///< tuned one after the other, each with options
  TuneOptions options;
  std::optional<std::uint64_t> seed;  ///< default: the scenario's seeds.base
  std::string out;                    ///< the file, for one label
  std::string out_dir;                ///< DIR/LABEL.gains.json, for any number of labels
};

void print_evaluation(const char* what, const Evaluation& e) {
  std::printf("  %-16s objective %-12.6g converged %d/%d\n", what, e.objective, e.converged, e.cells);
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

void run_tune(TuneCommand& c) {
  if (!c.out.empty() && !c.out_dir.empty()) throw std::invalid_argument("--out and --out-dir: give one of them");
  if (!c.out.empty() && c.labels.size() > 1) {
    throw std::invalid_argument("--out names one file, but --estimator names " + std::to_string(c.labels.size()) +
                                " estimators; use --out-dir for several");
  }
  const Scenario scenario = load_scenario(c.scenario);
  c.options.seed = c.seed.value_or(scenario.base_seed);
  // Every label is checked before the first search, which may take minutes.
  for (std::size_t i = 0; i < c.labels.size(); ++i) {
    estimator_index(scenario, c.labels[i]);
    if (std::find(c.labels.begin(), c.labels.begin() + static_cast<long>(i), c.labels[i]) !=
        c.labels.begin() + static_cast<long>(i)) {
      throw std::invalid_argument("--estimator names \"" + c.labels[i] + "\" twice");
    }
  }
  if (!c.out_dir.empty()) std::filesystem::create_directories(c.out_dir);
  for (const std::string& label : c.labels) {
    c.options.estimator = label;
    const TuneResult r = tune_gains(scenario, c.options);
    std::printf("%s: tuned %s (%s) of %s (%s, %d evaluations in %d searches, %.1f s)\n", scenario.name.c_str(),
                label.c_str(), joined(r.keys).c_str(), c.scenario.c_str(), c.options.objective.metric.c_str(),
                r.evaluations, r.searches, r.seconds);
    for (std::size_t i = 0; i < r.keys.size(); ++i) {
      std::printf("  %-22s %.6g -> %.6g\n", r.keys[i].c_str(), r.start_values[i], r.tuned_values[i]);
    }
    print_evaluation("train, start", r.train_start);
    print_evaluation("train, tuned", r.train_tuned);
    print_evaluation("test, start", r.test_start);
    print_evaluation("test, tuned", r.test_tuned);
    const std::string out = !c.out.empty()       ? c.out
                            : !c.out_dir.empty() ? (std::filesystem::path(c.out_dir) / (label + ".gains.json")).string()
                                                 : scenario.name + "." + label + ".gains.json";
    write_file_atomically(out, tuned_gains_json(scenario, c.options, r).dump(2) + "\n");
    std::printf("  wrote %s (use it with: stobench run %s --gains %s)\n", out.c_str(), c.scenario.c_str(), out.c_str());
  }
}

}  // namespace

void add_tune_commands(CLI::App& app) {
  auto c = std::make_shared<TuneCommand>();
  TuneOptions& o = c->options;
  CLI::App* cmd = app.add_subcommand("tune", "tune estimators' parameters by optimization (docs/gain_tuning.md)");
  cmd->add_option("scenario", c->scenario, "the scenario JSON file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--estimator", c->labels, "the labels of the estimators to tune, e.g. sto,luenberger_tuned")
      ->required()
      ->delimiter(',');
  cmd->add_option("--params", o.params,
                  "keys of their params to tune, e.g. alpha,lambda (each > 0, given or from the rule; "
                  "default: each estimator's natural parameters)")
      ->delimiter(',');
  std::string metrics;
  for (const auto& [name, line] : tune_metric_catalogue()) metrics += (metrics.empty() ? "" : ", ") + name;
  cmd->add_option("--metric", o.objective.metric, "the metric minimized: " + metrics)->capture_default_str();
  cmd->add_option("--time-weight", o.objective.time_weight, "added per second of convergence time [metric unit/s]")
      ->capture_default_str();
  cmd->add_option("--not-converged-penalty", o.objective.not_converged_penalty,
                  "the objective of a cell whose error never settles in its band")
      ->capture_default_str();
  cmd->add_option("--aggregate", o.objective.aggregate, "over the cells: median or mean")->capture_default_str();
  cmd->add_option("--train-seeds", o.train_seeds, "Monte Carlo seeds the search sees")->capture_default_str();
  cmd->add_option("--test-seeds", o.test_seeds, "held-out seeds the result is evaluated on")->capture_default_str();
  cmd->add_option("--seed", c->seed, "base of the train and test seeds and of the restarts (default: seeds.base)");
  cmd->add_option("--max-evaluations", o.search.max_evaluations, "objective evaluations, over every restart")
      ->capture_default_str();
  cmd->add_option("--restarts", o.search.restarts, "Nelder-Mead restarts from the best point")->capture_default_str();
  cmd->add_option("--initial-step", o.search.initial_step, "first simplex edge, in log(parameter)")
      ->capture_default_str();
  cmd->add_option("--x-tolerance", o.search.x_tolerance, "convergence: simplex size in log(parameter)")
      ->capture_default_str();
  cmd->add_option("--threads", o.threads, "worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--out", c->out, "the tuned-gains file, for one estimator (default: NAME.LABEL.gains.json)");
  cmd->add_option("--out-dir", c->out_dir, "write DIR/LABEL.gains.json for each estimator");
  cmd->callback([c] { run_tune(*c); });
}

}  // namespace stobench
