// stobench run, merge, report, list: studies described by scenario files.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "bench/cli/commands.h"
#include "bench/cli/scenario_inputs.h"
#include "bench/io/progress_bar.h"
#include "bench/io/provenance.h"
#include "bench/io/stop_signals.h"
#include "bench/registry/estimator_set.h"
#include "bench/registry/input_catalogue.h"
#include "bench/registry/plant_registry.h"
#include "bench/registry/rule_knowledge.h"
#include "bench/study/result_table.h"
#include "bench/study/scenario.h"
#include "bench/study/study_runner.h"
#include "bench/study/table_columns.h"
#include "bench/study/table_report.h"

namespace stobench {
namespace {

struct RunOptions {
  std::string scenario;
  std::string out = kDefaultOutputRoot;
  int threads = 0;
  std::string shard = "0/1";
  bool quiet = false;
  ScenarioInputs inputs;
};

/// Where a table's Markdown goes: beside it, table.json -> table.md.
std::string markdown_path_beside(const std::string& table_path) {
  return std::filesystem::path(table_path).replace_extension(".md").string();
}

/// Writes the Markdown of the table at table_path beside it, as `report` renders it, and says so, with the
/// table's warnings (rows that never converged).
void write_markdown_beside(const std::string& table_path, const char* indent) {
  const std::string markdown_path = markdown_path_beside(table_path);
  const nlohmann::json table = load_table(table_path);
  write_file_atomically(markdown_path, table_markdown(table));
  std::printf("%swrote %s and %s\n", indent, table_path.c_str(), markdown_path.c_str());
  for (const std::string& w : convergence_warnings(table)) std::printf("%swarning: %s\n", indent, w.c_str());
}

void run(const RunOptions& o) {
  const Scenario scenario = load_scenario(o.scenario, o.inputs);
  StudyOptions options;
  options.out_dir = o.out;
  options.threads = o.threads;
  options.shard = parse_shard(o.shard);
  options.progress = o.quiet ? ProgressStyle::kNone : ProgressBar::style_for_stderr();
  const StopSignals stop_signals;
  options.stop = stop_signals.requested();
  const StudyOutcome outcome = run_study(scenario, options);
  std::printf("%s: %ld cells in this shard, %ld resumed from disk, %ld run\n", scenario.name.c_str(),
              outcome.cells_in_shard, outcome.cells_resumed, outcome.cells_run);
  if (outcome.interrupted) {
    throw Interrupted(
        "interrupted; the finished cells are kept in " + outcome.study_dir + ", rerun the same command to resume",
        stop_signals.received());
  }
  if (outcome.table_path.empty()) {
    std::printf("  this shard is done; when every shard is, join them with: stobench merge DIRS... --out table.json\n");
    return;
  }
  write_markdown_beside(outcome.table_path, "  ");
}

void merge_shards(const std::vector<std::string>& shard_dirs, const std::string& table_path) {
  if (markdown_path_beside(table_path) == table_path) {
    throw std::invalid_argument("merge --out " + table_path +
                                ": give the table a .json name; its Markdown goes beside it as .md");
  }
  const int traces = merge_studies(shard_dirs, table_path);
  write_markdown_beside(table_path, "");
  if (traces > 0) {
    std::printf("gathered the traces of %d cell(s) in %s\n", traces,
                (std::filesystem::path(table_path).parent_path() / "traces").c_str());
  }
}

void print_catalogue(const char* title, const std::vector<std::pair<std::string, std::string>>& entries) {
  std::printf("%s:\n", title);
  for (const auto& [name, line] : entries) std::printf("  %-24s %s\n", name.c_str(), line.c_str());
}

/// Each rule with the knowledge keys it reads ("params": {"rule": ..., KEY: value}).
std::vector<std::pair<std::string, std::string>> rule_catalogue() {
  std::vector<std::pair<std::string, std::string>> rules;
  for (std::string_view name : estimator_names()) {
    rules.emplace_back("default/" + std::string(name), describe_rule_knowledge(rule_knowledge(name)));
  }
  rules.emplace_back("condition5", "super_twisting only: f_plus; optional: q, lambda_safety");
  return rules;
}

std::vector<std::pair<std::string, std::string>> knowledge_catalogue() {
  std::vector<std::pair<std::string, std::string>> keys;
  for (const KnowledgeKey& key : knowledge_keys()) keys.emplace_back(key.name, key.meaning);
  return keys;
}

}  // namespace

void add_run_commands(CLI::App& app) {
  auto run_options = std::make_shared<RunOptions>();
  CLI::App* run_cmd = app.add_subcommand("run", "run a study described by a scenario file (docs/scenario.md)");
  run_cmd->add_option("scenario", run_options->scenario, "the scenario JSON file")
      ->required()
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--out", run_options->out, "output directory; the study goes to OUT/NAME")->capture_default_str();
  run_cmd->add_option("--threads", run_options->threads, "worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  run_cmd->add_option("--shard", run_options->shard, "run shard i of N (0 <= i < N), e.g. for a Slurm job array")
      ->capture_default_str();
  run_cmd->add_flag("--quiet", run_options->quiet, "no progress on standard error");
  add_scenario_input_options(*run_cmd, run_options->inputs);
  run_cmd->callback([run_options] { run(*run_options); });

  auto merge_dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>();
  CLI::App* merge = app.add_subcommand("merge", "join the shard directories of one study into its results table");
  merge->add_option("shards", *merge_dirs, "the OUT/NAME directories of the shards")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge->add_option("--out", *merge_out, "the table file to write (its Markdown goes beside it, as .md)")->required();
  merge->callback([merge_dirs, merge_out] { merge_shards(*merge_dirs, *merge_out); });

  auto report_table = std::make_shared<std::string>();
  auto report_format = std::make_shared<std::string>(table_formats().front());
  CLI::App* report = app.add_subcommand("report", "render a results table on standard output");
  report->add_option("table", *report_table, "a table.json")->required()->check(CLI::ExistingFile);
  report->add_option("--format", *report_format, "markdown (default), csv (spreadsheets) or latex (booktabs)")
      ->check(CLI::IsMember(table_formats()));
  report->callback(
      [report_table, report_format] { std::cout << render_table(load_table(*report_table), *report_format); });

  CLI::App* list = app.add_subcommand("list",
                                      "list the plants, laws, controllers, sensor imperfections, disturbance terms, "
                                      "estimators and rules a scenario can name");
  list->callback([] {
    print_catalogue("plants", plant_catalogue());
    print_catalogue("friction laws", friction_law_catalogue());
    print_catalogue("controllers", controller_catalogue());
    print_catalogue("sensor imperfections (\"measurement\")", input_catalogue(sensor_imperfections()));
    print_catalogue("noise kinds (\"measurement.noise.kind\")", input_catalogue(noise_kinds()));
    print_catalogue("disturbance terms (\"disturbance.terms[i].kind\"; \"enters_as\": force | acceleration)",
                    input_catalogue(disturbance_term_kinds()));
    print_catalogue("estimators", estimator_catalogue());
    print_catalogue("tuning rules", rule_catalogue());
    print_catalogue("rule knowledge keys", knowledge_catalogue());
    print_catalogue("metrics", {{"convergence_time", "first time after which the error stays in its band"},
                                {"peak", "largest error over the run (peaking)"},
                                {"rms_after_convergence", "RMS error from the convergence time on"},
                                {"max_after_convergence", "largest error from the convergence time on"},
                                {"chattering", "total variation of the velocity estimate over the truth's"}});
  });
}

}  // namespace stobench
