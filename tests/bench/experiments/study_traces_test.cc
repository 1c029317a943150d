// The traces a study keeps of chosen cells (Scenario::traces): the samples of the paper's own single run,
// the cell's metrics recomputed from them (also when each estimator closes its own loop), every stride-th
// row, and the same bytes when a traced cell is run again.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "bench/experiments/paper_example.h"
#include "bench/io/json_document.h"
#include "bench/study/case_spec.h"
#include "bench/study/cell_files.h"
#include "bench/study/cell_runner.h"
#include "bench/study/study_runner.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

std::string file_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// A trace CSV as {column name: values}, the numbers read back as the doubles written.
std::map<std::string, std::vector<double>> read_trace(const std::string& text) {
  const std::vector<std::string> lines = lines_of(text);
  std::vector<std::string> names;
  std::stringstream header(lines.at(0));
  for (std::string name; std::getline(header, name, ',');) names.push_back(name);
  std::map<std::string, std::vector<double>> columns;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::stringstream row(lines[i]);
    std::size_t c = 0;
    for (std::string cell; std::getline(row, cell, ','); ++c) columns[names.at(c)].push_back(std::stod(cell));
    EXPECT_EQ(c, names.size()) << "row " << i;
  }
  return columns;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("stobench_traces_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

/// The paper's study (bench/scenarios/paper_example.json) at the config's sampling, with the paper's observer
/// and two baselines, tracing its one cell every stride-th sample.
Scenario traced_paper_study(const PaperExampleConfig& config, int stride) {
  const fs::path file = fs::path(STOBENCH_SOURCE_DIR) / "bench/scenarios/paper_example.json";
  nlohmann::json scenario = read_json_file(file.string());
  scenario["sampling"] = {{"delta", config.delta}, {"duration", config.duration}};
  nlohmann::json estimators = nlohmann::json::array();
  for (const nlohmann::json& e : scenario["estimators"]) {
    const std::string label = e.value("label", e["name"].get<std::string>());
    if (label == "super_twisting" || label == "luenberger" || label == "kalman") estimators.push_back(e);
  }
  scenario["estimators"] = estimators;
  scenario["traces"] = {{"cells", {"g0_r0"}}, {"stride", stride}};
  return parse_scenario(scenario, file.string());
}

StudyOutcome run_in(const Scenario& s, const fs::path& out) {
  StudyOptions options;
  options.out_dir = out.string();
  options.threads = 1;
  return run_study(s, options);
}

/// δ = 1e-4 over 0.3 s: 3001 samples, the super-twisting observer converged (Fig. 2) by the end.
PaperExampleConfig short_paper_run() {
  PaperExampleConfig config;
  config.delta = 1e-4;
  config.duration = 0.3;
  config.accuracy_window_start = 0.2;
  return config;
}

TEST(StudyTraces, TracedCellHoldsThePapersSingleRunAndItsMetrics) {
  const PaperExampleConfig config = short_paper_run();
  const Scenario study = traced_paper_study(config, 1);
  const fs::path dir = fresh_dir("paper");
  run_in(study, dir);
  const fs::path trace_path = trace_file((dir / study.name).string(), 0, 0);
  std::map<std::string, std::vector<double>> trace = read_trace(file_text(trace_path));

  // The same samples as `stobench paper`'s run: its times, its truth and its observer's estimates, bit for bit.
  const PaperExampleRun paper = run_paper_example(config);
  ASSERT_EQ(trace["t"].size(), paper.t.size());
  for (std::size_t k = 0; k < paper.t.size(); ++k) {
    ASSERT_EQ(trace["t"][k], paper.t[k]) << k;
    ASSERT_EQ(trace["q"][k], paper.truth[k].q[0]) << k;
    ASSERT_EQ(trace["qdot"][k], paper.truth[k].qdot[0]) << k;
    ASSERT_EQ(trace["super_twisting:q_hat"][k], paper.estimate[k].q[0]) << k;
    ASSERT_EQ(trace["super_twisting:qdot_hat"][k], paper.estimate[k].qdot[0]) << k;
  }

  // Every estimator's metrics, recomputed from the trace alone, are the cell's.
  const CaseSpec c = parse_case(study.grid.front().scenario, "inline: $");
  const std::vector<CellOnDisk> cells = read_cells((dir / study.name).string(), study);
  ASSERT_EQ(cells.size(), 1u);
  ASSERT_EQ(cells[0].cell.estimators.size(), 3u);
  for (const EstimatorOutcome& cell : cells[0].cell.estimators) {
    SCOPED_TRACE(cell.label);
    const std::vector<double>& q_hat = trace.at(cell.label + ":q_hat");
    const std::vector<double>& qdot_hat = trace.at(cell.label + ":qdot_hat");
    std::vector<double> e1(q_hat.size()), e2(q_hat.size());
    for (std::size_t k = 0; k < q_hat.size(); ++k) {
      e1[k] = std::abs(trace["q"][k] - q_hat[k]);
      e2[k] = std::abs(trace["qdot"][k] - qdot_hat[k]);
    }
    EstimatorOutcome recomputed;
    set_error_metrics(c, trace["t"], e1, e2, recomputed);
    EXPECT_EQ(to_json(recomputed.position), to_json(cell.position));
    EXPECT_EQ(to_json(recomputed.velocity), to_json(cell.velocity));
  }
  const nlohmann::json about = read_json_file(fs::path(trace_path).replace_extension(".json").string());
  EXPECT_EQ(about.at("scenario_fingerprint"), study.fingerprint);
  EXPECT_EQ(about.at("seed"), cells[0].cell.seed);
  EXPECT_EQ(about.at("columns").size(), trace.size());
  fs::remove_all(dir);
}

TEST(StudyTraces, StrideKeepsEveryKthRowAndARerunWritesTheSameBytes) {
  const PaperExampleConfig config = short_paper_run();
  const fs::path every = fresh_dir("every"), strided = fresh_dir("strided");
  const Scenario all_rows = traced_paper_study(config, 1), every_seventh = traced_paper_study(config, 7);
  // The trace chooses what is written, not what is computed: one fingerprint for both.
  EXPECT_EQ(all_rows.fingerprint, every_seventh.fingerprint);
  run_in(all_rows, every);
  run_in(every_seventh, strided);
  const std::vector<std::string> full = lines_of(file_text(trace_file((every / all_rows.name).string(), 0, 0)));
  const fs::path strided_trace = trace_file((strided / every_seventh.name).string(), 0, 0);
  const std::string strided_text = file_text(strided_trace);
  const std::vector<std::string> kept = lines_of(strided_text);
  ASSERT_EQ(kept.size(), 1 + (full.size() - 1 + 6) / 7);  // the header, and rows 0, 7, 14, ...
  EXPECT_EQ(kept[0], full[0]);
  for (std::size_t i = 1; i < kept.size(); ++i) ASSERT_EQ(kept[i], full[1 + 7 * (i - 1)]) << i;

  // Resumed with its trace on disk, the cell is not run again; without it, it is, and the trace is the same.
  EXPECT_EQ(run_in(every_seventh, strided).cells_run, 0);
  const std::string cell_before = file_text(cell_file((strided / every_seventh.name).string(), 0, 0));
  fs::remove(strided_trace);
  EXPECT_EQ(run_in(every_seventh, strided).cells_run, 1);
  EXPECT_EQ(file_text(strided_trace), strided_text);
  const auto reproducible = [](const std::string& cell) {
    nlohmann::json j = nlohmann::json::parse(cell);
    for (nlohmann::json& e : j.at("estimators")) e.erase("ns_per_step");
    return j;
  };
  EXPECT_EQ(reproducible(file_text(cell_file((strided / every_seventh.name).string(), 0, 0))),
            reproducible(cell_before));
  fs::remove_all(every);
  fs::remove_all(strided);
}

TEST(StudyTraces, AControllerFedTheEstimateGivesEachEstimatorItsOwnTruth) {
  const PaperExampleConfig config = short_paper_run();
  const fs::path file = fs::path(STOBENCH_SOURCE_DIR) / "bench/scenarios/paper_example.json";
  nlohmann::json scenario = read_json_file(file.string());
  scenario["sampling"] = {{"delta", config.delta}, {"duration", config.duration}};
  scenario["controller"]["feedback"] = "estimate";
  scenario["estimators"] = {scenario["estimators"][0], scenario["estimators"][1]};
  scenario["traces"] = {{"cells", {"g0_r0"}}};
  const Scenario study = parse_scenario(scenario, file.string());
  const fs::path dir = fresh_dir("feedback");
  run_in(study, dir);
  std::map<std::string, std::vector<double>> trace =
      read_trace(file_text(trace_file((dir / study.name).string(), 0, 0)));
  EXPECT_FALSE(trace.contains("q"));  // no truth shared by the estimators: each closes its own loop
  const CaseSpec c = parse_case(study.grid.front().scenario, "inline: $");
  const std::vector<CellOnDisk> cells = read_cells((dir / study.name).string(), study);
  ASSERT_EQ(cells.size(), 1u);
  for (const EstimatorOutcome& cell : cells[0].cell.estimators) {
    SCOPED_TRACE(cell.label);
    const std::vector<double>& q = trace.at(cell.label + ":q");
    const std::vector<double>& qdot = trace.at(cell.label + ":qdot");
    std::vector<double> e1(q.size()), e2(q.size());
    for (std::size_t k = 0; k < q.size(); ++k) {
      e1[k] = std::abs(q[k] - trace.at(cell.label + ":q_hat")[k]);
      e2[k] = std::abs(qdot[k] - trace.at(cell.label + ":qdot_hat")[k]);
    }
    EstimatorOutcome recomputed;
    set_error_metrics(c, trace["t"], e1, e2, recomputed);
    EXPECT_EQ(to_json(recomputed.velocity), to_json(cell.velocity));
  }
  EXPECT_NE(trace.at("super_twisting:q"), trace.at("luenberger:q"));  // two closed loops, two truths
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stobench
