#include "bench/cli/scenario_inputs.h"

#include <filesystem>

#include "bench/identification/identification_source.h"
#include "bench/io/json_document.h"
#include "bench/io/shell_quote.h"
#include "bench/tuning/gain_tuner.h"

namespace stobench {

void add_scenario_input_options(CLI::App& command, ScenarioInputs& inputs) {
  command
      .add_option("--gains", inputs.gains,
                  "tuned-gains file of `stobench tune` (repeatable): its params replace those of the estimator "
                  "with its label")
      ->check(CLI::ExistingFile);
  command.add_option("--identification", inputs.identifications,
                     "FILE[=LABEL[:condition5|levant]] (repeatable): the gains and nominal model of the super_twisting "
                     "(and levant) estimators, or of the one labelled LABEL, from an identification file of "
                     "`stobench identify` (docs/identification.md)");
  command
      .add_option("--traces", inputs.traces,
                  "cells g<G>_r<R> (comma-separated) whose time series to keep in OUT/NAME/traces/, in place of "
                  "the scenario's \"traces\"; a finished cell without its trace is run again")
      ->delimiter(',');
  command.add_option("--trace-stride", inputs.trace_stride, "keep every k-th sample in a trace")
      ->check(CLI::Range(1, 1 << 30));
}

Scenario load_scenario(const std::string& path, const ScenarioInputs& inputs) {
  nlohmann::json document = read_json_file(path);
  for (const std::string& file : inputs.gains) document = apply_tuned_gains(document, read_json_file(file), file);
  for (const std::string& text : inputs.identifications) {
    const IdentificationUse use = parse_identification_use(text);
    document = apply_identification(document, path, read_json_file(use.file), use);
  }
  Scenario scenario = parse_scenario(document, path);
  if (!inputs.traces.empty()) {
    scenario.traces.cells.clear();
    for (const std::string& cell : inputs.traces) {
      scenario.traces.cells.push_back(parse_cell_id(cell, scenario, "--traces"));
    }
  }
  if (inputs.trace_stride > 0) scenario.traces.stride = inputs.trace_stride;
  return scenario;
}

std::string run_arguments(const ScenarioInputs& inputs) {
  namespace fs = std::filesystem;
  std::string arguments;
  for (const std::string& file : inputs.gains) arguments += " --gains " + shell_quote(fs::absolute(file).string());
  for (const std::string& text : inputs.identifications) {
    // FILE is the text up to its last '=' (parse_identification_use): what follows it stays as given.
    const std::string file = parse_identification_use(text).file;
    arguments += " --identification " + shell_quote(fs::absolute(file).string() + text.substr(file.size()));
  }
  if (!inputs.traces.empty()) {
    std::string cells;
    for (const std::string& cell : inputs.traces) cells += (cells.empty() ? "" : ",") + cell;
    arguments += " --traces " + shell_quote(cells);
  }
  if (inputs.trace_stride > 0) arguments += " --trace-stride " + std::to_string(inputs.trace_stride);
  return arguments;
}

}  // namespace stobench
