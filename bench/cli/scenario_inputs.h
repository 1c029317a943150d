#pragma once
// What `run` and `slurm` put in place in a scenario before its study runs: tuned gains, identified
// gains and models, the cells to trace. One set of options serves both, so a study submitted to
// Slurm runs exactly the study `run` would run on one machine.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "bench/study/scenario.h"

namespace stobench {

struct ScenarioInputs {
  std::vector<std::string> gains;            ///< tuned-gains files, applied in order
  std::vector<std::string> identifications;  ///< FILE[=LABEL[:RULE]], applied in order, after the gains
  std::vector<std::string> traces;           ///< cells g<G>_r<R> to trace, in place of the scenario's
  int trace_stride = 0;                      ///< 0: the scenario's (1 without one)
};

/// --gains, --identification, --traces and --trace-stride on command.
void add_scenario_input_options(CLI::App& command, ScenarioInputs& inputs);

/// The scenario file at path with the inputs in place; every error names its file and JSON path,
/// or the option.
Scenario load_scenario(const std::string& path, const ScenarioInputs& inputs);

/// The same inputs as arguments of `stobench run` (each with a leading space), their files by
/// absolute path: a batch script runs from Slurm's spool directory.
std::string run_arguments(const ScenarioInputs& inputs);

}  // namespace stobench
