#include "bench/study/study_runner.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

#include "bench/study/case_spec.h"
#include "bench/study/cell_files.h"
#include "bench/study/cell_runner.h"
#include "bench/study/result_table.h"
#include "tests/bench/study/study_test_files.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

/// A small study: 2 grid points × 4 seeds, two estimators.
nlohmann::json small_study(const std::string& name, int seeds = 4) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.7853981633974483], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 2e-4, "duration": 0.6},
    "estimators": [{"name": "super_twisting", "label": "a", "params": {"alpha": 20, "lambda": 17}},
                   {"name": "super_twisting", "label": "b", "params": {"rule": "default", "f_plus": 10, "acceleration_bound": 80}}],
    "sweep": {"sampling.delta": [2e-4, 4e-4]}
  })");
  j["name"] = name;
  j["seeds"] = {{"base", 42}, {"count", seeds}};
  return j;
}

using testing::fresh_dir;
using testing::metrics_of;
using testing::rows_of;

StudyOutcome run(const Scenario& s, const fs::path& out, int threads, Shard shard = {}) {
  StudyOptions o;
  o.out_dir = out.string();
  o.threads = threads;
  o.shard = shard;
  return run_study(s, o);
}

TEST(StudyRunner, RowsAreByteIdenticalOnOneAndTwoThreads) {
  const Scenario s = parse_scenario(small_study("threads"), "inline");
  const fs::path one = fresh_dir("one"), two = fresh_dir("two");
  const StudyOutcome a = run(s, one, 1), b = run(s, two, 2);
  ASSERT_FALSE(a.table_path.empty());
  EXPECT_EQ(a.cells_run, 8);
  EXPECT_EQ(rows_of(a.table_path), rows_of(b.table_path));
  fs::remove_all(one);
  fs::remove_all(two);
}

/// small_study with Gaussian noise, quantization, jitter, a delay and a disturbance: every
/// random draw comes from the cell's seed.
nlohmann::json noisy_study(const std::string& name) {
  nlohmann::json j = small_study(name);
  j["measurement"] = {{"noise", {{"kind", "gaussian"}, {"std", 1e-4}}},
                      {"quantization", {{"counts_per_revolution", 1 << 16}}},
                      {"delay_samples", 1},
                      {"jitter", 0.1}};
  j["disturbance"] = {{"bias", 0.1}, {"amplitude", 0.2}, {"frequency", 3.0}};
  return j;
}

TEST(StudyRunner, NoisyRowsAreByteIdenticalOnOneAndTwoThreads) {
  const Scenario s = parse_scenario(noisy_study("noisy_threads"), "inline");
  const fs::path one = fresh_dir("noisy_one"), two = fresh_dir("noisy_two");
  const StudyOutcome a = run(s, one, 1), b = run(s, two, 2);
  ASSERT_FALSE(a.table_path.empty());
  EXPECT_EQ(rows_of(a.table_path), rows_of(b.table_path));
  fs::remove_all(one);
  fs::remove_all(two);
}

/// A short study on the two-link arm, noisy, with model-based observers: its truth and the
/// observers' model evaluate the arm's mass matrix, Coriolis and gravity terms with
/// estimators/portable_trig.h, as the pendulum's gravity term in small_study does.
nlohmann::json arm_study(const std::string& name) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1",
    "plant": {"type": "two_link_arm"},
    "initial_state": {"q": [0.3, -0.2], "qdot": [0.0, 0.0]},
    "controller": {"type": "tracking", "law": "computed_torque", "kp": 100, "kd": 20, "amplitude": 0.5, "omega": 1},
    "sampling": {"delta": 1e-3, "duration": 0.3},
    "measurement": {"noise": {"kind": "gaussian", "std": 1e-5}},
    "seeds": {"base": 3, "count": 3},
    "estimators": [
      {"name": "super_twisting", "params": {"rule": "default", "f_plus": 20, "acceleration_bound": 60,
                                            "initial_position_spread": 0.3, "initial_velocity_spread": 1.0}},
      {"name": "luenberger", "params": {"rule": "default", "f_plus": 20, "acceleration_bound": 60,
                                        "initial_position_spread": 0.3, "initial_velocity_spread": 1.0}}],
    "sweep": {"sampling.delta": [1e-3, 2e-3]}
  })");
  j["name"] = name;
  return j;
}

TEST(StudyRunner, ArmRowsAreByteIdenticalOnOneAndTwoThreadsAndAcrossShards) {
  const Scenario s = parse_scenario(arm_study("arm"), "inline");
  const fs::path one = fresh_dir("arm_one"), two = fresh_dir("arm_two"), shard0 = fresh_dir("arm_shard0"),
                 shard1 = fresh_dir("arm_shard1");
  const StudyOutcome a = run(s, one, 1), b = run(s, two, 2);
  ASSERT_FALSE(a.table_path.empty());
  EXPECT_EQ(a.cells_run, 6);
  EXPECT_EQ(rows_of(a.table_path), rows_of(b.table_path));
  const StudyOutcome first = run(s, shard0, 1, {0, 2}), second = run(s, shard1, 1, {1, 2});
  const std::string merged = (one / "merged.json").string();
  merge_studies({first.study_dir, second.study_dir}, merged);
  EXPECT_EQ(rows_of(merged), rows_of(a.table_path));
  for (const fs::path& d : {one, two, shard0, shard1}) fs::remove_all(d);
}

TEST(ResultTable, RowsListTheCellsPerSeedValuesOfTheMainMetrics) {
  // The noisy study's replicates differ, so a value put under the wrong seed or row shows; bands at the
  // noise's scale, so the runs converge and have an error after convergence.
  nlohmann::json scenario = noisy_study("per_seed");
  scenario["metrics"] = {{"position_band", 1e-3}, {"velocity_band", 0.5}};
  const Scenario s = parse_scenario(scenario, "inline");
  const fs::path dir = fresh_dir("per_seed");
  const StudyOutcome outcome = run(s, dir, 2);
  const nlohmann::json table = load_table(outcome.table_path);
  const std::vector<CellResult> cells = join_cells(read_cells(outcome.study_dir, s));
  const auto value_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  ASSERT_EQ(table["rows"].size(), s.grid.size() * s.estimator_labels.size());
  bool seeds_differ = false;
  for (const nlohmann::json& row : table["rows"]) {
    const int g = row["grid_index"];
    const std::size_t e =
        std::find(s.estimator_labels.begin(), s.estimator_labels.end(), row["estimator"]) - s.estimator_labels.begin();
    for (const char* block : {"velocity", "position"}) {
      const nlohmann::json& rms = row[block]["rms_after_convergence"]["values"];
      const nlohmann::json& time = row[block]["convergence_time"]["values"];
      ASSERT_EQ(rms.size(), static_cast<std::size_t>(s.seed_count));
      ASSERT_EQ(time.size(), static_cast<std::size_t>(s.seed_count));
      for (int r = 0; r < s.seed_count; ++r) {
        const EstimatorOutcome& o = cells[static_cast<std::size_t>(g * s.seed_count + r)].estimators[e];
        const ErrorMetrics& m = std::string(block) == "velocity" ? o.velocity : o.position;
        EXPECT_EQ(rms[r], value_or_null(m.rms_after_convergence)) << block << " g" << g << " r" << r;
        EXPECT_EQ(time[r], m.convergence_time ? nlohmann::json(*m.convergence_time) : nlohmann::json(nullptr));
      }
      seeds_differ = seeds_differ || (rms.front().is_number() && rms.front() != rms.back());
    }
    EXPECT_FALSE(row["velocity"]["peak"].contains("values"));  // the main metrics only
  }
  EXPECT_TRUE(seeds_differ);
  // A table from before the values were listed still reads; values that disagree with their summary do not.
  nlohmann::json old = table;
  for (nlohmann::json& row : old["rows"]) row["velocity"]["rms_after_convergence"].erase("values");
  EXPECT_NO_THROW(parse_table(old.dump(), "old.json"));
  nlohmann::json edited = table;
  edited["rows"][1]["velocity"]["rms_after_convergence"]["values"].push_back(1.0);
  try {
    parse_table(edited.dump(), "edited.json");
    ADD_FAILURE() << "a per-seed value more than the summary counts was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rows[1].velocity.rms_after_convergence.values"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(RunCell, NoisyReplicatesDifferAndTheSameSeedRepeatsExactly) {
  const Scenario s = parse_scenario(noisy_study("noisy_cells"), "inline");
  const CaseSpec c = parse_case(s.grid[0].scenario, "inline");
  const std::string first = metrics_of(run_cell(c, 0, 0, 7));
  EXPECT_EQ(first, metrics_of(run_cell(c, 0, 0, 7)));
  EXPECT_NE(first, metrics_of(run_cell(c, 0, 1, 8)));
  // Noise-free, the seed changes nothing.
  const CaseSpec quiet = parse_case(parse_scenario(small_study("quiet"), "inline").grid[0].scenario, "inline");
  EXPECT_EQ(metrics_of(run_cell(quiet, 0, 0, 7)), metrics_of(run_cell(quiet, 0, 0, 8)));
}

// Without jitter the seed drives only the sensor, so the replicates of a grid point share its
// truth (TruthCache) and a worker reuses its buffers (CellWorkspace): the cells must be exactly
// those computed from scratch, for noise, quantization, a delay and a disturbance, whatever the
// order the cells come in (grid points interleaved, a seed repeated, a buffer reused by another
// grid point's longer or shorter run).
TEST(RunCell, SharedTruthAndReusedBuffersGiveTheCellsComputedFromScratch) {
  nlohmann::json j = noisy_study("shared_truth");
  j["measurement"].erase("jitter");
  j["estimators"].push_back({{"name", "kalman"}, {"params", {{"noise_density", 1e3}, {"measurement_variance", 1e-8}}}});
  const Scenario s = parse_scenario(j, "inline");
  const std::vector<CaseSpec> cases = {parse_case(s.grid[0].scenario, "inline"),
                                       parse_case(s.grid[1].scenario, "inline")};
  TruthCache cache(1);  // smaller than the grid: an evicted grid point is simulated again
  CellWorkspace workspace;
  const std::vector<std::pair<int, std::uint64_t>> order = {{0, 7}, {0, 8}, {1, 7}, {0, 9}, {1, 8}, {0, 7}};
  for (const auto& [g, seed] : order) {
    EXPECT_EQ(metrics_of(run_cell(cases[g], g, 0, seed, &cache, &workspace)),
              metrics_of(run_cell(cases[g], g, 0, seed)))
        << "grid point " << g << ", seed " << seed;
  }
  // The noise is still the seed's: two seeds of one grid point differ.
  EXPECT_NE(metrics_of(run_cell(cases[0], 0, 0, 7, &cache, &workspace)),
            metrics_of(run_cell(cases[0], 0, 0, 8, &cache, &workspace)));
}

TEST(RunCell, AStopRequestReachesTheEstimatorsStepsAsWellAsTheTruth) {
  // With the grid point's truth already in the cache, the only loops left in a cell are the
  // estimators' steps, so a cell that still throws RunStopped was stopped there; without a cache
  // the truth's sampling loop sees it first.
  nlohmann::json j = small_study("stopped");
  const CaseSpec c = parse_case(parse_scenario(j, "inline").grid[0].scenario, "inline");
  TruthCache cache(1);
  CellWorkspace workspace;
  run_cell(c, 0, 0, 7, &cache, &workspace);
  const std::atomic<bool> stop{true};
  EXPECT_THROW(run_cell(c, 0, 0, 8, &cache, &workspace, nullptr, StopRequest(&stop)), RunStopped);
  EXPECT_THROW(run_cell(c, 0, 0, 8, nullptr, nullptr, nullptr, StopRequest(&stop)), RunStopped);
  const std::atomic<bool> never{false};
  EXPECT_EQ(metrics_of(run_cell(c, 0, 0, 8, &cache, &workspace, nullptr, StopRequest(&never))),
            metrics_of(run_cell(c, 0, 0, 8)));
}

TEST(RunCell, EveryPlantLawAndControllerRuns) {
  struct Variant {
    nlohmann::json plant, controller;
    int n;
  };
  const nlohmann::json stribeck = {{"law", "stribeck"}}, lugre = {{"law", "lugre"}};
  const std::vector<Variant> variants = {
      {{{"type", "pendulum"}, {"friction", {{"static_friction", 0.3}}}}, {{"type", "twisting"}}, 1},
      {{{"type", "mass_spring"}, {"stiffness", 10}, {"friction", stribeck}}, {{"type", "step"}}, 1},
      {{{"type", "mass_spring"}, {"friction", lugre}}, {{"type", "chirp"}, {"end_frequency", 2}}, 1},
      {{{"type", "stick_slip_rig"}}, {{"type", "none"}}, 1},
      {{{"type", "stick_slip_rig"}, {"friction", lugre}},
       {{"type", "multisine"}, {"amplitudes", {0.1, 0.2}}, {"frequencies", {1, 3}}},
       1},
      {{{"type", "two_link_arm"}}, {{"type", "tracking"}}, 2},
      {{{"type", "two_link_arm"}, {"friction", {stribeck, stribeck}}}, {{"type", "tracking"}, {"law", "pd"}}, 2},
      {{{"type", "two_link_arm"}, {"friction", lugre}}, {{"type", "tracking"}}, 2},
  };
  for (const Variant& v : variants) {
    nlohmann::json j = small_study("plants");
    j["plant"] = v.plant;
    j["controller"] = v.controller;
    j["initial_state"] = {{"q", std::vector<double>(v.n, 0.1)}, {"qdot", std::vector<double>(v.n, 0.0)}};
    j["sampling"] = {{"delta", 1e-4}, {"duration", 0.05}};
    j["estimators"][0]["model"] = {{"mismatch", {{"parameter_fraction", 0.1}, {"friction", {{"coulomb", 0.2}}}}}};
    j.erase("sweep");
    const CaseSpec c = parse_case(parse_scenario(j, "inline").grid[0].scenario, "inline");
    const CellResult cell = run_cell(c, 0, 0, 1);
    ASSERT_EQ(cell.estimators.size(), 2u) << v.plant.dump();
    for (const EstimatorOutcome& e : cell.estimators) {
      // The 500 samples all reach the metrics, and the errors are finite (no NaN, no blow-up).
      EXPECT_EQ(e.steps, 501) << v.plant.dump();
      EXPECT_TRUE(std::isfinite(e.velocity.peak)) << v.plant.dump() << " " << e.label;
    }
  }
}

TEST(StudyRunner, MergedShardsGiveTheSingleRunTable) {
  const Scenario s = parse_scenario(small_study("shards"), "inline");
  const fs::path single = fresh_dir("single"), shard0 = fresh_dir("shard0"), shard1 = fresh_dir("shard1");
  const StudyOutcome whole = run(s, single, 2);
  const StudyOutcome first = run(s, shard0, 1, {0, 2});
  const StudyOutcome second = run(s, shard1, 1, {1, 2});
  EXPECT_TRUE(first.table_path.empty());  // a shard alone is not the study
  EXPECT_EQ(first.cells_in_shard + second.cells_in_shard, 8);
  const std::string merged = (single / "merged.json").string();
  merge_studies({first.study_dir, second.study_dir}, merged);
  EXPECT_EQ(rows_of(merged), rows_of(whole.table_path));
  EXPECT_THROW(merge_studies({first.study_dir}, merged), std::invalid_argument);  // incomplete
  for (const fs::path& d : {single, shard0, shard1}) fs::remove_all(d);
}

TEST(StudyRunner, MergeOnTheCommandLineWritesTheMarkdownAsRunDoes) {
  const Scenario s = parse_scenario(small_study("merge_markdown"), "inline");
  const fs::path shard0 = fresh_dir("md_shard0"), shard1 = fresh_dir("md_shard1"), joined = fresh_dir("md_joined");
  const StudyOutcome first = run(s, shard0, 1, {0, 2});
  const StudyOutcome second = run(s, shard1, 1, {1, 2});
  const std::string merge_command = std::string(STOBENCH_BINARY) + " merge " + testing::shell_quote(first.study_dir) +
                                    " " + testing::shell_quote(second.study_dir) + " --out ";
  const fs::path table = joined / "merge_markdown" / "table.json";
  const testing::CommandResult r = testing::run_command(merge_command + testing::shell_quote(table.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path markdown = joined / "merge_markdown" / "table.md";
  EXPECT_NE(r.output.find("wrote " + table.string() + " and " + markdown.string()), std::string::npos) << r.output;
  std::ifstream in(markdown);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(written, table_markdown(load_table(table.string())));
  // A Markdown name for the table would overwrite it with its own rendering: refused.
  const testing::CommandResult md = testing::run_command(merge_command + testing::shell_quote(markdown.string()));
  EXPECT_EQ(md.exit_code, 2) << md.output;
  EXPECT_NE(md.output.find("give the table a .json name"), std::string::npos) << md.output;
  // A failure names merge, not run.
  std::ofstream(joined / "not_a_directory") << "x";
  const testing::CommandResult blocked =
      testing::run_command(merge_command + testing::shell_quote((joined / "not_a_directory" / "table.json").string()));
  EXPECT_EQ(blocked.exit_code, 1) << blocked.output;
  EXPECT_NE(blocked.output.find("stobench: merge failed: cannot create directory"), std::string::npos)
      << blocked.output;
  for (const fs::path& d : {shard0, shard1, joined}) fs::remove_all(d);
}

TEST(StudyRunner, ProgressInALogIsALinePerTenthWithoutCarriageReturns) {
  // run_command reads standard error through a pipe, as a batch job's log does.
  const fs::path out = fresh_dir("progress_lines");
  fs::create_directories(out);
  const std::string scenario_path = (out / "s.json").string();
  std::ofstream(scenario_path) << small_study("progress_lines").dump();
  const testing::CommandResult r =
      testing::run_command(std::string(STOBENCH_BINARY) + " run " + testing::shell_quote(scenario_path) + " --out " +
                           testing::shell_quote(out.string()) + " --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("progress_lines: 1/8 ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("progress_lines: 8/8 (100 %), "), std::string::npos) << r.output;
  const testing::CommandResult quiet =
      testing::run_command(std::string(STOBENCH_BINARY) + " run " + testing::shell_quote(scenario_path) + " --out " +
                           testing::shell_quote((out / "quiet").string()) + " --quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_NE(quiet.output.find("0 resumed from disk, 8 run"), std::string::npos) << quiet.output;
  EXPECT_EQ(quiet.output.find("/8 ("), std::string::npos) << quiet.output;
  fs::remove_all(out);
}

TEST(StudyRunner, ResumesFromTheFinishedCellsAndRefusesAnotherStudy) {
  const Scenario s = parse_scenario(small_study("resume"), "inline");
  const fs::path out = fresh_dir("resume");
  const StudyOutcome full = run(s, out, 2);
  const std::string expected = rows_of(full.table_path);
  fs::remove(fs::path(full.study_dir) / "cells" / "g1_r2.json");
  fs::remove(fs::path(full.study_dir) / "table.json");
  const StudyOutcome again = run(s, out, 2);
  EXPECT_EQ(again.cells_resumed, 7);
  EXPECT_EQ(again.cells_run, 1);
  EXPECT_EQ(rows_of(again.table_path), expected);
  nlohmann::json changed = small_study("resume");
  changed["sampling"]["duration"] = 0.5;
  EXPECT_THROW(run(parse_scenario(changed, "inline"), out, 1), std::invalid_argument);
  fs::remove_all(out);
}

/// Starts `stobench run` on a 80-cell study, sends it `signal` once 5 cells are on disk, checks
/// what the signal left, then reruns the same command and checks that the study finishes with the
/// table of an uninterrupted run. Returns the interrupted process's wait status.
int interrupt_then_resume(int signal, const std::string& name) {
  const fs::path out = fresh_dir(name), reference = fresh_dir(name + "_reference");
  fs::create_directories(out);
  nlohmann::json study = small_study(name, 40);
  study["sampling"]["duration"] = 1.0;
  const std::string scenario_path = (out / (name + ".json")).string();
  std::ofstream(scenario_path) << study.dump(2);
  const std::string binary = STOBENCH_BINARY;
  const pid_t child = ::fork();
  if (child < 0) return -1;
  if (child == 0) {
    ::execl(binary.c_str(), binary.c_str(), "run", scenario_path.c_str(), "--out", out.c_str(), "--threads", "1",
            "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path cells = out / name / "cells";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto finished_cells = [&] {
    long n = 0;
    if (fs::exists(cells)) {
      for (const auto& e : fs::directory_iterator(cells)) n += e.path().extension() == ".json";
    }
    return n;
  };
  while (finished_cells() < 5 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(child, signal);
  int status = 0;
  ::waitpid(child, &status, 0);
  const long before = finished_cells();
  EXPECT_LT(before, 80) << "the study finished before the signal; make it longer";
  EXPECT_FALSE(fs::exists(out / name / "table.json"));

  const testing::CommandResult resumed =
      testing::run_command(binary + " run " + testing::shell_quote(scenario_path) + " --out " +
                           testing::shell_quote(out.string()) + " --quiet");
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find(std::to_string(before) + " resumed from disk"), std::string::npos) << resumed.output;
  const StudyOutcome uninterrupted = run(parse_scenario(study, "inline"), reference, 2);
  EXPECT_EQ(rows_of((out / name / "table.json").string()), rows_of(uninterrupted.table_path));
  fs::remove_all(out);
  fs::remove_all(reference);
  return status;
}

TEST(StudyRunner, AKilledRunResumesToTheUninterruptedTable) {
  // SIGKILL mid-study: cells written before the kill are whole (atomic rename), the rest rerun.
  const int status = interrupt_then_resume(SIGKILL, "killed");
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
}

TEST(StudyRunner, SigintStopsCleanlyWithCode130AndResumes) {
  // SIGINT: the runner finishes the cells in progress, keeps them, and exits 130.
  const int status = interrupt_then_resume(SIGINT, "interrupted");
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
}

TEST(StudyRunner, AnOutputThatCannotBeWrittenIsAClearErrorAndWritesNothing) {
  // The output "directory" is a regular file: nothing can be created below it (root ignores
  // permission bits, so a read-only directory would not test this as root).
  const fs::path base = fresh_dir("unwritable");
  fs::create_directories(base);
  const fs::path blocker = base / "not_a_directory";
  std::ofstream(blocker) << "x";
  const std::string scenario_path = (base / "s.json").string();
  std::ofstream(scenario_path) << small_study("unwritable", 1).dump();
  const testing::CommandResult r =
      testing::run_command(std::string(STOBENCH_BINARY) + " run " + testing::shell_quote(scenario_path) + " --out " +
                           testing::shell_quote(blocker.string()) + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("stobench: run failed: cannot create directory"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(blocker.string()), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(blocker), 1u);
  fs::remove_all(base);
}

TEST(StudyRunner, EveryExampleScenarioRunsInAShortVersion) {
  for (const auto& entry : fs::directory_iterator(fs::path(STOBENCH_SOURCE_DIR) / "bench/scenarios")) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    nlohmann::json j = nlohmann::json::parse(in);
    j["sampling"]["duration"] = std::max(0.02, 20 * j["sampling"]["delta"].get<double>());
    j["seeds"] = {{"base", 1}, {"count", 1}};
    j.erase("sweep");                                     // one grid point: the scenario's own values
    j["traces"] = {{"cells", {"g0_r0"}}, {"stride", 7}};  // in place of the full grid's cells, which may be gone
    const fs::path out = fresh_dir("example");
    const StudyOutcome o = run(parse_scenario(j, entry.path().string()), out, 2);
    EXPECT_FALSE(o.table_path.empty()) << entry.path();
    EXPECT_TRUE(fs::exists(trace_file(o.study_dir, 0, 0))) << entry.path();
    fs::remove_all(out);
  }
}

TEST(Shard, ParsesIOfNAndRejectsTheRest) {
  const Shard s = parse_shard("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"5/5", "-1/2", "1", "a/b", "1/0", "1/2x", ""})
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
}

TEST(ResultTable, RequiresEveryFieldTheMarkdownShows) {
  // Found by the table fuzzer: a table without seeds.count passed the reader and then threw
  // nlohmann's out_of_range in table_markdown. Every field the Markdown reads is required.
  const std::string minimal = R"({"schema": "stobench/table/v2", "study": "x", "seeds": {}, "rows": []})";
  try {
    parse_table(minimal, "t.json");
    FAIL() << "a table without seeds.count was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("seeds.count"), std::string::npos) << e.what();
  }
  std::ifstream in(std::string(STOBENCH_SOURCE_DIR) + "/results/studies/paper_example/table.json");
  const nlohmann::json published = nlohmann::json::parse(in);
  EXPECT_FALSE(table_markdown(parse_table(published.dump(), "t.json")).empty());
  for (const char* key : {"grid_index", "runs", "diverged_runs"}) {
    nlohmann::json table = published;
    table["rows"][0].erase(key);
    try {
      parse_table(table.dump(), "t.json");
      ADD_FAILURE() << "a row without " << key << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("rows[0].") + key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace stobench
