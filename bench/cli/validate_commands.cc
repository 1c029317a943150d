// stobench validate: scenario files checked without running them, every error of a file listed at once.

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/io/json_document.h"
#include "bench/study/scenario.h"

namespace stobench {
namespace {

/// Every error of the scenario file at path: one that cannot be read as JSON has that one.
std::vector<std::string> scenario_file_errors(const std::string& path) {
  nlohmann::json document;
  try {
    document = read_json_file(path);
  } catch (const std::invalid_argument& e) {
    return {e.what()};
  }
  return scenario_errors(document, path);
}

std::string counted(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

/// Prints each file's verdict: "FILE: valid (...)", or "FILE: N errors" and the errors, one a line.
void validate(const std::vector<std::string>& files) {
  std::size_t invalid = 0;
  for (const std::string& file : files) {
    const std::vector<std::string> errors = scenario_file_errors(file);
    if (errors.empty()) {
      const Scenario s = load_scenario(file);
      std::printf("%s: valid (%s x %s, %s)\n", file.c_str(),
                  counted(s.grid.size(), "grid point", "grid points").c_str(),
                  counted(static_cast<std::size_t>(s.seed_count), "seed", "seeds").c_str(),
                  counted(s.estimator_labels.size(), "estimator", "estimators").c_str());
      continue;
    }
    ++invalid;
    std::printf("%s: %s\n", file.c_str(), counted(errors.size(), "error", "errors").c_str());
    for (const std::string& e : errors) std::printf("  %s\n", e.c_str());
  }
  std::fflush(stdout);
  if (invalid > 0) {
    throw std::invalid_argument(std::to_string(invalid) + " of " +
                                counted(files.size(), "scenario file", "scenario files") +
                                (invalid == 1 ? " has" : " have") + " errors (listed above)");
  }
}

}  // namespace

void add_validate_commands(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = app.add_subcommand(
      "validate",
      "check scenario files without running them: every error of a file at once (the first of each section: plant, "
      "controller, sampling, measurement, disturbance, metrics, each estimator, sweep, seeds ...), each with its "
      "file, JSON path and what to change; exit code 0 when every file is valid, 2 otherwise");
  cmd->add_option("files", *files, "the scenario JSON files (docs/scenario.md)")->required();
  cmd->callback([files] { validate(*files); });
}

}  // namespace stobench
