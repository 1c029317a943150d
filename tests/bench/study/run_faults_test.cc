// Faults at run time, end to end through the runner: corrupted samples in the stream are
// rejected and counted by every estimator (estimators/measurement_screen.h), and an estimator
// whose state grows without bound is reported as diverged, never as numbers (bench/metrics/divergence.h).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/result_table.h"
#include "bench/study/scenario.h"
#include "bench/study/study_runner.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

/// The paper's pendulum at δ = 1e-4 for 1 s, with four estimators at their rule gains.
nlohmann::json pendulum_study(const std::string& name) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.7853981633974483], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-4, "duration": 1.0},
    "seeds": {"base": 3, "count": 2},
    "estimators": [
      {"name": "super_twisting", "params": {"rule": "default", "f_plus": 17, "acceleration_bound": 80}},
      {"name": "luenberger", "params": {"rule": "default", "f_plus": 17, "acceleration_bound": 80}},
      {"name": "ekf", "params": {"rule": "default", "f_plus": 17, "acceleration_bound": 80, "noise_std": 1e-5}},
      {"name": "kalman", "params": {"rule": "default", "f_plus": 17, "acceleration_bound": 80, "noise_std": 1e-5}}
    ],
    "metrics": {"position_band": 1e-3, "velocity_band": 0.2}
  })");
  j["name"] = name;
  return j;
}

TEST(RunFaults, CorruptedSamplesAreCountedByEveryEstimatorWhichStaysFiniteAndConverges) {
  // 1 % of the samples NaN, then ±Inf, then 1e12 spikes: each estimator refuses the same samples
  // (they see one stream), about p N of them (5 binomial standard deviations), and still converges.
  constexpr double kP = 0.01;
  for (const char* kind : {"nan", "inf", "spike"}) {
    nlohmann::json j = pendulum_study(std::string("faults_") + kind);
    j["measurement"] = {{"faults", {{"probability", kP}, {"kind", kind}}}};
    const Scenario s = parse_scenario(j, "inline");
    const CaseSpec c = parse_case(s.grid[0].scenario, "inline");
    const CellResult cell = run_cell(c, 0, 0, 11);
    const long n = cell.estimators.front().steps;
    const double sd = std::sqrt(n * kP * (1 - kP));
    for (const EstimatorOutcome& o : cell.estimators) {
      EXPECT_FALSE(o.diverged) << kind << " " << o.label;
      EXPECT_EQ(o.rejected_measurements, cell.estimators.front().rejected_measurements) << kind << " " << o.label;
      EXPECT_NEAR(static_cast<double>(o.rejected_measurements), n * kP, 5 * sd) << kind << " " << o.label;
      EXPECT_TRUE(o.velocity.convergence_time.has_value()) << kind << " " << o.label;
      EXPECT_TRUE(std::isfinite(o.velocity.rms_after_convergence)) << kind << " " << o.label;
    }
  }
}

/// A joint with stiff viscous friction, b/J = 50 / 0.05 = 1000 1/s, sampled at δ = 3 ms: the
/// explicit Euler step of a model's velocity term multiplies its error by 1 − δ b/J = −2 every
/// sample, so an observer that integrates its model explicitly diverges (a factor 2^k), while
/// a model-free Kalman filter has nothing stiff to integrate.
nlohmann::json stiff_joint_study(const std::string& name) {
  nlohmann::json j = pendulum_study(name);
  j["plant"]["friction"] = {{"law", "coulomb_viscous"}, {"coulomb", 0.25}, {"viscous", 50}};
  j["sampling"]["delta"] = 3e-3;
  return j;
}

TEST(RunFaults, ADivergingEstimatorIsReportedAsDivergedNeverAsNumbers) {
  nlohmann::json j = stiff_joint_study("diverging");
  j["estimators"] = nlohmann::json::parse(R"([
    {"name": "luenberger", "label": "explicit_model", "params": {"omega_n": 100, "zeta": 0.7}},
    {"name": "kalman", "label": "model_free", "params": {"noise_density": 1e4, "measurement_variance": 1e-8}}
  ])");
  const Scenario s = parse_scenario(j, "inline");
  const fs::path out = fs::temp_directory_path() / ("stobench_test_diverging_" + std::to_string(::getpid()));
  fs::remove_all(out);
  StudyOptions options;
  options.out_dir = out.string();
  options.threads = 2;
  const StudyOutcome outcome = run_study(s, options);
  ASSERT_FALSE(outcome.table_path.empty());
  const nlohmann::json table = load_table(outcome.table_path);
  const nlohmann::json& diverging = table.at("rows").at(0);
  const nlohmann::json& bounded = table.at("rows").at(1);
  ASSERT_EQ(diverging.at("estimator"), "explicit_model");
  EXPECT_EQ(diverging.at("diverged_runs"), 2);
  EXPECT_EQ(diverging.at("converged_fraction"), 0.0);
  for (const char* metric : {"peak", "rms_after_convergence", "max_after_convergence"}) {
    EXPECT_TRUE(diverging.at("velocity").at(metric).at("median").is_null()) << metric;
    EXPECT_EQ(diverging.at("velocity").at(metric).at("count"), 0) << metric;
  }
  EXPECT_EQ(bounded.at("diverged_runs"), 0);
  EXPECT_TRUE(bounded.at("velocity").at("peak").at("median").is_number());
  const std::string markdown = table_markdown(table);
  EXPECT_NE(markdown.find("| explicit_model | diverged |"), std::string::npos) << markdown;
  EXPECT_EQ(markdown.find("| model_free | diverged |"), std::string::npos) << markdown;
  fs::remove_all(out);
}

TEST(RunFaults, AnEstimatorFedBackThatDivergesIsReportedAndTheRunFinishes) {
  // The same diverging observer inside the loop: the twisting controller's input stays bounded
  // (it uses only signs), the plant stays finite, and the run is reported as diverged.
  nlohmann::json j = stiff_joint_study("diverging_feedback");
  j["controller"]["feedback"] = "estimate";
  j["estimators"] = nlohmann::json::parse(R"([{"name": "super_twisting", "params": {"alpha": 20, "lambda": 17}}])");
  const Scenario s = parse_scenario(j, "inline");
  const CellResult cell = run_cell(parse_case(s.grid[0].scenario, "inline"), 0, 0, 1);
  ASSERT_EQ(cell.estimators.size(), 1u);
  EXPECT_TRUE(cell.estimators[0].diverged);
  EXPECT_FALSE(cell.estimators[0].velocity.convergence_time.has_value());
}

TEST(RunFaults, AFullDiskIsAClearErrorKeepsTheFinishedCellsAndTheRerunResumes) {
  // The disk fills up while the study runs: the shell limits the size of any file stobench writes
  // to 4 KiB (ulimit -f, with SIGXFSZ ignored so a write past it fails with EFBIG, as on a full
  // disk). Every cell file (about 1 KiB) is written, the table (about 10 KiB) is not: the error
  // says so, no partial table is left, and a rerun with room resumes the 8 cells to the table.
  nlohmann::json j = pendulum_study("full_disk");
  j["sweep"] = {{"sampling.delta", {1e-4, 2e-4}}};
  j["seeds"] = {{"base", 1}, {"count", 4}};
  j["estimators"] = nlohmann::json::parse(R"([{"name": "super_twisting", "params": {"alpha": 20, "lambda": 17}}])");
  const fs::path base = fs::temp_directory_path() / ("stobench_test_full_disk_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  const std::string scenario_path = (base / "s.json").string();
  std::ofstream(scenario_path) << j.dump();
  const std::string command = std::string(STOBENCH_BINARY) + " run " + testing::shell_quote(scenario_path) + " --out " +
                              testing::shell_quote(base.string()) + " --quiet --threads 1";
  const testing::CommandResult full = testing::run_command("trap '' XFSZ; ulimit -f 4; " + command);
  EXPECT_EQ(full.exit_code, 1) << full.output;
  EXPECT_NE(full.output.find("disk full?"), std::string::npos) << full.output;
  const fs::path study = base / "full_disk";
  EXPECT_FALSE(fs::exists(study / "table.json"));
  int cells = 0, leftovers = 0;
  for (const auto& entry : fs::directory_iterator(study / "cells")) {
    ++cells;
    leftovers += entry.path().string().find(".tmp.") != std::string::npos;
  }
  EXPECT_EQ(cells, 8);
  EXPECT_EQ(leftovers, 0) << "a temporary file was left behind";
  const testing::CommandResult resumed = testing::run_command(command);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("8 resumed from disk, 0 run"), std::string::npos) << resumed.output;
  EXPECT_TRUE(fs::exists(study / "table.json"));
  fs::remove_all(base);
}

}  // namespace
}  // namespace stobench
