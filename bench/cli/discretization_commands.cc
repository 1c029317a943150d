// stobench discretizations: the super-twisting observer's discrete forms against δ on the
// paper's example (bench/experiments/discretization_study.h).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/experiments/discretization_study.h"
#include "bench/io/provenance.h"

namespace stobench {
namespace {

struct DiscretizationOptions {
  PaperExampleConfig config;
  std::vector<std::string> schemes{"explicit_euler", "semi_implicit", "implicit"};
  std::vector<double> deltas{1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2};
  double timing_seconds = 0.05;
  std::string out = std::string(kDefaultOutputRoot) + "/discretizations";
};

void print_study(const DiscretizationStudy& study, const PaperExampleConfig& config) {
  std::printf("super-twisting discretizations on the paper's pendulum (window [%g, %g] s)\n",
              config.accuracy_window_start, config.duration);
  std::printf("  %-15s %9s %11s %11s %10s %12s %9s\n", "scheme", "delta", "max|e1|", "max|e2|", "TV ratio",
              "friction err", "ns/step");
  for (const DiscretizationPoint& p : study.points) {
    std::printf("  %-15s %9.3g %11.4g %11.4g %10.4g %12.4g %9.3g\n",
                std::string(discretization_name(p.discretization)).c_str(), p.delta, p.max_position_error,
                p.max_velocity_error, p.chattering_ratio, p.friction.max_abs_error, p.ns_per_step.value_or(0.0));
  }
  for (const DiscretizationFit& f : study.fits) {
    std::printf("  %-15s slopes: e1 %s (theory 2), e2 %.3f (theory 1); gamma1 %.4g, gamma2 %.4g\n",
                std::string(discretization_name(f.discretization)).c_str(),
                f.position ? std::to_string(f.position->slope).c_str() : "n/a", f.velocity.slope, f.gamma1, f.gamma2);
  }
}

void run_discretizations(const DiscretizationOptions& options) {
  std::vector<Discretization> schemes;
  for (const std::string& name : options.schemes) schemes.push_back(parse_discretization(name));
  const DiscretizationStudy study =
      run_discretization_study(options.config, schemes, options.deltas, options.timing_seconds);
  print_study(study, options.config);
  nlohmann::json config = options.config.describe();
  config["observer"].erase("discretization");
  config["schemes"] = options.schemes;
  config["deltas"] = options.deltas;
  config["timing_seconds"] = options.timing_seconds;
  config["friction_settle_time"] = 5.0 * options.config.injection_time_constant;
  const nlohmann::json doc = {{"kind", "discretization_study"},
                              {"provenance", provenance_json()},
                              {"config", config},
                              {"results", to_json(study)}};
  const std::string path = (std::filesystem::path(options.out) / "discretizations.json").string();
  write_file_atomically(path, doc.dump(2) + "\n");
  std::printf("  wrote %s\n", path.c_str());
}

}  // namespace

void add_discretization_commands(CLI::App& app) {
  auto options = std::make_shared<DiscretizationOptions>();
  CLI::App* cmd = app.add_subcommand(
      "discretizations", "compare the observer's discretizations against delta: accuracy, chattering, cost");
  PaperExampleConfig& c = options->config;
  cmd->add_option("--schemes", options->schemes, "discretizations: " + discretization_names())->capture_default_str();
  cmd->add_option("--deltas", options->deltas, "sampling intervals [s]")->capture_default_str();
  cmd->add_option("--duration", c.duration, "simulated time [s]")->capture_default_str();
  cmd->add_option("--alpha", c.alpha, "observer gain alpha")->capture_default_str();
  cmd->add_option("--lambda", c.lambda, "observer gain lambda")->capture_default_str();
  cmd->add_option("--injection-time-constant", c.injection_time_constant,
                  "time constant of the equivalent injection's low-pass filter [s]")
      ->capture_default_str();
  cmd->add_option("--window-start", c.accuracy_window_start, "accuracy window [start, duration] [s]")
      ->capture_default_str();
  cmd->add_option("--timing-seconds", options->timing_seconds, "minimum wall clock per timing (0: no timing)")
      ->capture_default_str();
  cmd->add_option("--out", options->out, "output directory")->capture_default_str();
  cmd->callback([options] { run_discretizations(*options); });
}

}  // namespace stobench
