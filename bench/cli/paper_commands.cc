// stobench paper, stobench theorem2: the paper's example (Section 4) and Theorem 2's δ sweep.

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/experiments/paper_example.h"
#include "bench/experiments/theorem2_sweep.h"
#include "bench/io/provenance.h"
#include "bench/io/trace_csv.h"

namespace stobench {
namespace {

/// The options shared by the subcommands that run the paper's example.
void add_paper_options(CLI::App& app, PaperExampleConfig& c) {
  app.add_option("--delta", c.delta, "sampling interval delta [s]")->capture_default_str();
  app.add_option("--duration", c.duration, "simulated time [s]")->capture_default_str();
  app.add_option("--alpha", c.alpha, "observer gain alpha")->capture_default_str();
  app.add_option("--lambda", c.lambda, "observer gain lambda")->capture_default_str();
  app.add_option("--f-plus", c.f_plus, "the bound f+ for the condition (5) check")->capture_default_str();
  app.add_option("--q", c.q, "the constant q in (0,1) of condition (5)")->capture_default_str();
  app.add_option("--observer-start", c.observer_start, "observer initial state: zero, or measured (x̂1(0) = y(0))")
      ->transform(
          CLI::CheckedTransformer(std::map<std::string, ObserverStart>{{"zero", ObserverStart::kZero},
                                                                       {"measured", ObserverStart::kMeasuredPosition}},
                                  CLI::ignore_case));
  app.add_option("--feedback", c.feedback, "what the controller is fed: true, or estimate")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, ControllerFeedback>{{"true", ControllerFeedback::kTrueState},
                                                    {"estimate", ControllerFeedback::kEstimate}},
          CLI::ignore_case));
  std::map<std::string, Discretization> discretizations;
  for (Discretization d : kAllDiscretizations) discretizations.emplace(std::string(discretization_name(d)), d);
  app.add_option("--discretization", c.discretization, "the observer's discrete form: " + discretization_names())
      ->transform(CLI::CheckedTransformer(discretizations, CLI::ignore_case));
  app.add_option("--injection-time-constant", c.injection_time_constant,
                 "time constant of the equivalent injection's low-pass filter [s]")
      ->capture_default_str();
  app.add_option("--window-start", c.accuracy_window_start, "accuracy window [start, duration] [s]")
      ->capture_default_str();
}

nlohmann::json document(const char* kind, const nlohmann::json& config, const nlohmann::json& results) {
  return {{"kind", kind}, {"provenance", provenance_json()}, {"config", config}, {"results", results}};
}

void print_paper_summary(const PaperExampleSummary& s) {
  const auto time_or_never = [](const ErrorMetrics& m) {
    return m.convergence_time ? std::to_string(*m.convergence_time) + " s" : std::string("never");
  };
  std::printf("super-twisting observer on the paper's pendulum\n");
  std::printf("  velocity error e2: converged (|e2| <= %g) at %s, peak %.4g rad/s, max after %.4g rad/s\n",
              s.velocity.band, time_or_never(s.velocity).c_str(), s.velocity.peak, s.velocity.max_after_convergence);
  std::printf("  position error e1: converged (|e1| <= %g) at %s, peak %.4g rad, max after %.4g rad\n", s.position.band,
              time_or_never(s.position).c_str(), s.position.peak, s.position.max_after_convergence);
  std::printf("  max |e1|, |e2| in the accuracy window: %.3g rad, %.3g rad/s\n", s.max_position_error_in_window,
              s.max_velocity_error_in_window);
  std::printf("  condition (5): %s (lambda_min %.4g, margin %+.3f); max friction term over the run %.3g\n",
              s.gain_check.satisfied ? "satisfied" : "NOT satisfied", s.gain_check.lambda_min, s.gain_check.margin,
              s.max_friction_term);
}

std::string seconds_or_never(const ErrorMetrics& m) {
  if (!m.convergence_time) return "never";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4f", *m.convergence_time);
  return buffer;
}

/// The side-by-side table: per estimator and error, the convergence time into its band, the
/// peak over the run, and the RMS and max after convergence.
void print_comparison(const std::vector<EstimatorOutcome>& rows, ControllerFeedback feedback) {
  if (rows.empty()) return;
  std::printf("\nestimators side by side, %s (position band %g rad, velocity band %g rad/s)\n",
              feedback == ControllerFeedback::kTrueState ? "on the same samples" : "each in its own closed loop",
              rows.front().position.band, rows.front().velocity.band);
  std::printf("  %-15s | %9s %10s %10s %10s | %9s %10s %10s %10s\n", "estimator", "e1 conv s", "peak", "rms after",
              "max after", "e2 conv s", "peak", "rms after", "max after");
  for (const EstimatorOutcome& r : rows) {
    std::printf("  %-15s | %9s %10.3g %10.3g %10.3g | %9s %10.3g %10.3g %10.3g\n", r.label.c_str(),
                seconds_or_never(r.position).c_str(), r.position.peak, r.position.rms_after_convergence,
                r.position.max_after_convergence, seconds_or_never(r.velocity).c_str(), r.velocity.peak,
                r.velocity.rms_after_convergence, r.velocity.max_after_convergence);
  }
}

void run_paper(const PaperExampleConfig& config, const std::string& out_dir, int trace_stride) {
  const PaperExampleRun run = run_paper_example(config);
  const PaperExampleSummary summary = summarize(config, run);
  print_paper_summary(summary);
  const std::vector<EstimatorOutcome> comparison = compare_estimators(config);
  print_comparison(comparison, config.feedback);
  nlohmann::json results = to_json(summary);
  results["estimators"] = nlohmann::json::array();
  for (const EstimatorOutcome& row : comparison) results["estimators"].push_back(comparison_row_to_json(row));
  const std::filesystem::path dir(out_dir);
  write_file_atomically((dir / "summary.json").string(),
                        document("paper_example", config.describe(), results).dump(2) + "\n");
  write_file_atomically((dir / "trace.csv").string(), trace_csv<1>(run.t, run.truth, run.estimate, trace_stride));
  std::printf("  wrote %s and %s\n", (dir / "summary.json").c_str(), (dir / "trace.csv").c_str());
}

void run_theorem2(const PaperExampleConfig& config, const std::vector<double>& deltas, const std::string& out_dir) {
  const Theorem2Result result = run_theorem2_sweep(config, deltas);
  std::printf("Theorem 2 on the paper's pendulum (max errors over [%g, %g] s)\n", config.accuracy_window_start,
              config.duration);
  std::printf("  %10s  %12s  %12s\n", "delta", "max|e1|", "max|e2|");
  for (const Theorem2Point& p : result.points) {
    std::printf("  %10.3g  %12.4g  %12.4g\n", p.delta, p.max_position_error, p.max_velocity_error);
  }
  std::printf("  fitted slopes: e1 %.3f (theory 2), e2 %.3f (theory 1); gamma1 %.4g, gamma2 %.4g\n",
              result.position_fit.slope, result.velocity_fit.slope, result.gamma1, result.gamma2);
  nlohmann::json config_json = config.describe();
  config_json["deltas"] = deltas;
  const std::string path = (std::filesystem::path(out_dir) / "theorem2.json").string();
  write_file_atomically(path, document("theorem2_sweep", config_json, to_json(result)).dump(2) + "\n");
  std::printf("  wrote %s\n", path.c_str());
}

struct PaperOptions {
  PaperExampleConfig config;
  std::string estimators = "all";
  std::string out = std::string(kDefaultOutputRoot) + "/paper_example";
  int trace_stride = 10;
};

struct Theorem2Options {
  PaperExampleConfig config;
  std::vector<double> deltas{1e-3, 3e-4, 1e-4, 3e-5, 1e-5};
  std::string out = std::string(kDefaultOutputRoot) + "/theorem2";
};

}  // namespace

void add_paper_commands(CLI::App& app) {
  auto paper_options = std::make_shared<PaperOptions>();
  CLI::App* paper = app.add_subcommand("paper", "run the paper's example (Section 4) and write its trace and summary");
  add_paper_options(*paper, paper_options->config);
  paper->add_option("--out", paper_options->out, "output directory")->capture_default_str();
  paper->add_option("--trace-stride", paper_options->trace_stride, "write every k-th sample to trace.csv")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  paper
      ->add_option(
          "--estimators", paper_options->estimators,
          "comma-separated estimators to compare, or all: " +
              [] {
                std::string names;
                for (std::string_view n : estimator_names()) names += (names.empty() ? "" : ",") + std::string(n);
                return names;
              }())
      ->capture_default_str();
  paper->callback([paper_options] {
    paper_options->config.estimators = parse_estimator_list(paper_options->estimators);
    run_paper(paper_options->config, paper_options->out, paper_options->trace_stride);
  });

  auto sweep_options = std::make_shared<Theorem2Options>();
  CLI::App* theorem2 = app.add_subcommand("theorem2", "sweep delta and fit the accuracy orders of Theorem 2");
  add_paper_options(*theorem2, sweep_options->config);
  theorem2->add_option("--deltas", sweep_options->deltas, "sampling intervals [s]")->capture_default_str();
  theorem2->add_option("--out", sweep_options->out, "output directory")->capture_default_str();
  theorem2->callback(
      [sweep_options] { run_theorem2(sweep_options->config, sweep_options->deltas, sweep_options->out); });
}

}  // namespace stobench
