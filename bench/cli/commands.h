#pragma once
// Each group of stobench subcommands registers itself on the command line here; its callback runs
// the command. A failed command throws: std::invalid_argument for bad input (exit code 2), any
// other exception for a failed run (exit code 1). See stobench_main.cc.

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace stobench {

/// Thrown by a command stopped by SIGINT or SIGTERM after keeping its finished work; the command
/// line exits with the shell's code for that signal, 128 + its number (bench/io/stop_signals.h).
struct Interrupted : std::runtime_error {
  Interrupted(const std::string& what, int signal) : std::runtime_error(what), exit_code(128 + signal) {}
  int exit_code;
};

/// Where a command writes when no --out is given: a working directory under the current one,
/// never the published results/ (which only scripts/demo.sh writes, with explicit --out).
inline constexpr const char* kDefaultOutputRoot = "stobench-out";

/// paper, theorem2: the paper's example (Section 4) and the δ sweep of Theorem 2.
void add_paper_commands(CLI::App& app);

/// run, merge, report, list: studies described by scenario files.
void add_run_commands(CLI::App& app);

/// validate: scenario files checked without running them, every error of a file listed at once.
void add_validate_commands(CLI::App& app);

/// discretizations: the super-twisting observer's discrete forms against δ.
void add_discretization_commands(CLI::App& app);

/// identify, simulate-log: friction identification from a log, and simulated logs.
void add_identify_commands(CLI::App& app);

/// estimate: estimators run on a recorded log, with traces and metrics against a reference velocity.
void add_estimate_commands(CLI::App& app);

/// replay: a logged closed loop simulated again from its reference with identified parameters.
void add_replay_commands(CLI::App& app);

/// stick-slip: one run of the stick-slip rig (plants/stick_slip_rig.h), for its figure.
void add_plant_commands(CLI::App& app);

/// tune: an estimator's parameters chosen by optimization over a scenario's seeds.
void add_tune_commands(CLI::App& app);

/// bench-report: a stobench_benchmarks JSON file as a Markdown table with ratios to the floors.
void add_bench_report_commands(CLI::App& app);

/// slurm: a study submitted to Slurm as a job array of shards and a job that merges them.
void add_slurm_commands(CLI::App& app);

}  // namespace stobench
