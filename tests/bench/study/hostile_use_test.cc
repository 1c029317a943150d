// The built binary driven as a careless or hostile user would: files that are not what they
// claim are refused with exit code 2 and a message naming the file and the JSON path (never a
// crash or a library exception); nothing is written outside --out; and a study directory holds
// one scenario's results, however runs and merges are started.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/io/json_document.h"
#include "tests/support/run_command.h"
#include "tests/support/stobench_binary.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;
using testing::shell_quote;

using testing::kStobenchBinary;

/// A study of 2 seeds × 2 estimators that runs in a fraction of a second.
nlohmann::json tiny_study(const std::string& name) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.7853981633974483], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-3, "duration": 0.05},
    "seeds": {"base": 5, "count": 2},
    "estimators": [{"name": "super_twisting", "label": "a", "params": {"alpha": 20, "lambda": 17}},
                   {"name": "luenberger", "label": "b", "params": {"rule": "default", "f_plus": 17, "acceleration_bound": 80}}]
  })");
  j["name"] = name;
  return j;
}

std::string contents(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// Files under dir whose name marks a temporary of an atomic write.
long temporaries_under(const fs::path& dir) {
  long n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    n += e.path().filename().string().find(".tmp.") != std::string::npos;
  return n;
}

/// Each test works in a fresh directory of its own, dir_; studies go to dir_/out.
class HostileUse : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("stobench_hostile_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "out");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  /// The command line of `stobench run` on a scenario file into dir_/out.
  std::string run_line(const std::string& scenario) const {
    return kStobenchBinary + " run " + shell_quote(scenario) + " --quiet --out " + shell_quote((dir_ / "out").string());
  }

  testing::CommandResult stobench(const std::string& arguments) const {
    return testing::run_command(kStobenchBinary + " " + arguments);
  }

  /// `stobench merge SHARDS... --out dir_/t.json`.
  testing::CommandResult merge(const std::vector<fs::path>& shards) const {
    std::string line = "merge";
    for (const fs::path& d : shards) line.append(" ").append(shell_quote(d.string()));
    return stobench(line.append(" --out ").append(shell_quote((dir_ / "t.json").string())));
  }

  /// Runs a study into dir_/out; returns its study directory.
  fs::path run_study_file(const nlohmann::json& study) const {
    const std::string name = study["name"].get<std::string>();
    const testing::CommandResult r = testing::run_command(run_line(write(name + ".json", study.dump())));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return dir_ / "out" / name;
  }
  fs::path run_tiny(const std::string& name) const { return run_study_file(tiny_study(name)); }

  fs::path dir_;
};

/// The command exits with exit_code and its message holds every fragment.
void expect_refused(const testing::CommandResult& r, const std::vector<std::string>& fragments, int exit_code = 2) {
  EXPECT_EQ(r.exit_code, exit_code) << r.output;
  for (const std::string& f : fragments) EXPECT_NE(r.output.find(f), std::string::npos) << f << "\n" << r.output;
  EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("json.exception"), std::string::npos) << r.output;
}

TEST_F(HostileUse, DeeplyNestedJsonIsRefusedByRunReportAndMerge) {
  // python3 -c "print('['*100000+']'*100000)" > d.json; stobench report d.json: SIGSEGV (139) before.
  const std::string deep = write("d.json", std::string(100000, '[') + std::string(100000, ']'));
  const std::string nested = "nested more than 64 levels deep";
  expect_refused(stobench("report " + deep), {deep + ": $[0]", nested});
  expect_refused(testing::run_command(run_line(deep)), {deep + ": $[0]", nested});
  const std::string good = write("good.json", tiny_study("good").dump());
  expect_refused(testing::run_command(run_line(good) + " --gains " + deep), {deep, nested});
  fs::create_directories(dir_ / "shard");
  fs::copy_file(deep, dir_ / "shard" / "scenario.json");
  expect_refused(merge({dir_ / "shard"}), {(dir_ / "shard" / "scenario.json").string() + ": $[0]", nested});
  // Deep inside a value of a valid scenario, too.
  nlohmann::json s = tiny_study("deep_value");
  const std::string text = s.dump();
  const std::string inner =
      write("inner.json",
            text.substr(0, text.size() - 1) + ", \"x\": " + std::string(70000, '[') + std::string(70000, ']') + "}");
  expect_refused(testing::run_command(run_line(inner)), {inner + ": $.x[0]", nested});
  EXPECT_FALSE(fs::exists(dir_ / "t.json"));
}

TEST_F(HostileUse, ATableWithoutASeedCountIsRefused) {
  // Found by the table fuzzer: nlohmann's out_of_range escaped from `report` before.
  const std::string table = write("t.json", R"({"schema":"stobench/table/v2","study":"x","seeds":{},"rows":[]})");
  expect_refused(stobench("report " + table), {table + ": $.seeds.count: missing; this field is required"});
}

TEST_F(HostileUse, ANumberBeyondADoubleNamesTheFileAndThePath) {
  const std::string message = "the number 1e400 is out of the range of a double";
  nlohmann::json s = tiny_study("huge");
  std::string text = s.dump();
  const std::string duration = "\"duration\":0.05";
  ASSERT_NE(text.find(duration), std::string::npos);
  text.replace(text.find(duration), duration.size(), "\"duration\":1e400");
  const std::string scenario = write("huge.json", text);
  expect_refused(testing::run_command(run_line(scenario)), {scenario + ": $.sampling.duration: " + message});
  const std::string gains = write("gains.json", R"({"label": "a", "params": {"alpha": 1e400}})");
  const std::string good = write("good.json", tiny_study("good").dump());
  expect_refused(testing::run_command(run_line(good) + " --gains " + gains), {gains + ": $.params.alpha: " + message});
  const fs::path study = run_tiny("cell_number");
  const fs::path cell = study / "cells" / "g0_r0.json";
  nlohmann::json j = read_json_file(cell.string());
  std::string cell_text = j.dump();
  const std::string steps = "\"steps\":" + std::to_string(j["estimators"][1]["steps"].get<long>());
  cell_text.replace(cell_text.rfind(steps), steps.size(), "\"steps\":1e400");
  std::ofstream(cell) << cell_text;
  fs::remove(study / "table.json");
  expect_refused(merge({study}), {cell.string() + ": $.estimators[1].steps: " + message});
}

TEST_F(HostileUse, AHugeArrayIndexInASweepPathIsRefused) {
  nlohmann::json s = tiny_study("index");
  s["sweep"] = {{"estimators[99999999999999999999].params.alpha", {1, 2}}};
  const std::string scenario = write("index.json", s.dump());
  expect_refused(testing::run_command(run_line(scenario)),
                 {scenario + ": $.sweep[\"estimators[99999999999999999999].params.alpha\"]: the index "
                             "[99999999999999999999] in sweep path"});
}

/// Rewrites a cell file of a finished study through edit, and removes the table.
template <class Edit>
void edit_cell(const fs::path& study, const std::string& name, Edit edit) {
  const fs::path cell = study / "cells" / name;
  nlohmann::json j = read_json_file(cell.string());
  edit(j);
  std::ofstream(cell) << j.dump();
  fs::remove(study / "table.json");
}

TEST_F(HostileUse, ACellWithoutTheScenariosEstimatorsIsRefusedByPath) {
  // `vector::_M_range_check` escaped before: a cell with fewer estimators than the scenario.
  const fs::path study = run_tiny("fewer");
  const std::string scenario = (dir_ / "fewer.json").string();
  const std::string cell = (study / "cells" / "g0_r1.json").string();
  edit_cell(study, "g0_r1.json", [](nlohmann::json& j) { j["estimators"].erase(1); });
  const std::string message = cell + ": $.estimators: 1 estimator(s), but study \"fewer\" runs 2";
  expect_refused(merge({study}), {message});
  expect_refused(testing::run_command(run_line(scenario)), {message});
  // Reordered: the metrics would be attributed to the wrong estimator.
  const fs::path reordered = run_tiny("reordered");
  edit_cell(reordered, "g0_r0.json", [](nlohmann::json& j) { std::swap(j["estimators"][0], j["estimators"][1]); });
  expect_refused(merge({reordered}),
                 {(reordered / "cells" / "g0_r0.json").string() +
                  ": $.estimators[0].label: \"b\", but estimator 0 of study \"reordered\" is \"a\""});
  EXPECT_FALSE(fs::exists(dir_ / "t.json"));
}

TEST_F(HostileUse, ACellOfTheWrongSeedOrNegativePeakIsRefused) {
  const fs::path study = run_tiny("seed");
  const std::string cell = (study / "cells" / "g0_r1.json").string();
  std::uint64_t seed0 = 0;
  edit_cell(study, "g0_r0.json", [&](nlohmann::json& j) { seed0 = j["seed"].get<std::uint64_t>(); });
  edit_cell(study, "g0_r1.json", [&](nlohmann::json& j) { j["seed"] = seed0; });
  expect_refused(merge({study}),
                 {cell + ": $.seed: seed " + std::to_string(seed0) + ", but replicate 1 of study \"seed\" has seed"});
  const fs::path negative = run_tiny("negative");
  edit_cell(negative, "g0_r0.json", [](nlohmann::json& j) { j["estimators"][0]["velocity"]["peak"] = -1.0; });
  expect_refused(merge({negative}), {(negative / "cells" / "g0_r0.json").string() +
                                     ": $.estimators[0].velocity.peak: expected a number >= 0 or null"});
}

TEST_F(HostileUse, AStrayCopyOfACellIsRefusedNotCountedAsFinished) {
  // A `g0_r1 (copy).json` made the shard "done" with no table before.
  const fs::path study = run_tiny("stray");
  fs::remove(study / "table.json");
  fs::remove(study / "cells" / "g0_r0.json");
  fs::copy_file(study / "cells" / "g0_r1.json", study / "cells" / "g0_r1 (copy).json");
  expect_refused(testing::run_command(run_line((dir_ / "stray.json").string())),
                 {(study / "cells" / "g0_r1 (copy).json").string() +
                  ": holds cell (grid point 0, replicate 1), whose file is g0_r1.json; a stray copy? remove it"});
}

TEST_F(HostileUse, TwoDifferentCopiesOfACellRefuseTheMerge) {
  // The first argument's copy won before.
  const fs::path first = run_tiny("copies");
  const fs::path second = dir_ / "second";
  fs::copy(first, second, fs::copy_options::recursive);
  const testing::CommandResult same = merge({first, second});
  EXPECT_EQ(same.exit_code, 0) << same.output;  // equal copies are one cell
  edit_cell(second, "g0_r1.json", [](nlohmann::json& j) { j["estimators"][1]["position"]["peak"] = 123.0; });
  fs::remove(dir_ / "t.json");
  expect_refused(merge({first, second}),
                 {(first / "cells" / "g0_r1.json").string() + " and " + (second / "cells" / "g0_r1.json").string() +
                  " are two different results of one cell"});
  EXPECT_FALSE(fs::exists(dir_ / "t.json"));
}

// Writes stay inside --out.

TEST_F(HostileUse, AStudyNameMustBeOnePathComponent) {
  // ".." wrote the table into the parent of --out before, "." into --out itself.
  std::ofstream(dir_ / "table.json") << "precious";
  for (const char* name : {"..", ".", "a/b", "", "x\\y", "a b"}) {
    nlohmann::json study = tiny_study("x");
    study["name"] = name;
    const std::string path = write("named.json", study.dump());
    expect_refused(testing::run_command(run_line(path)),
                   {path + ": $.name: expected a name of letters, digits, '_', '-' and '.', other than"});
  }
  EXPECT_EQ(contents(dir_ / "table.json"), "precious");
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

TEST_F(HostileUse, APlantedSymlinkAtATemporaryNameIsNeverWrittenThrough) {
  // The temporaries were PATH.tmp.PID, opened following symlinks: a link planted there made `run`
  // overwrite its target. The shell's pid is the run's (exec), so the links sit at the names the
  // run tries first.
  const fs::path victim = dir_ / "victim.txt";
  std::ofstream(victim) << "precious";
  const std::string path = write("planted.json", tiny_study("planted").dump());
  const fs::path study = dir_ / "out" / "planted";
  fs::create_directories(study / "cells");
  std::string plant;
  for (const char* file : {"scenario.json", "cells/g0_r0.json", "cells/g0_r1.json", "table.json", "table.md"}) {
    for (int n = 0; n < 3; ++n) {
      plant += "ln -s " + shell_quote(victim.string()) + " " + shell_quote((study / file).string()) + ".tmp.$$." +
               std::to_string(n) + "; ";
    }
  }
  const testing::CommandResult r = testing::run_command("sh -c " + shell_quote(plant + "exec " + run_line(path)));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(contents(victim), "precious");
  EXPECT_TRUE(fs::exists(study / "table.json"));
  long links = 0;
  for (const auto& e : fs::recursive_directory_iterator(study)) links += fs::is_symlink(e.symlink_status());
  EXPECT_EQ(links, 15) << "the planted links were not there, so nothing was tested";
}

TEST_F(HostileUse, TheLeftoversOfADeadWriterAreRemovedByTheNextRun) {
  // `ulimit -f` with SIGXFSZ at its default kills the run while it writes the table (6.5 KiB;
  // the cells are 1.1 KiB; the limit is 4 blocks of 512 B in sh): its temporary stays. The next
  // run removes it.
  const std::string path = write("killed.json", tiny_study("killed").dump());
  const fs::path study = dir_ / "out" / "killed";
  const testing::CommandResult killed = testing::run_command("ulimit -f 4; " + run_line(path) + " --threads 1");
  EXPECT_EQ(killed.exit_code, 128 + SIGXFSZ) << killed.output;
  ASSERT_EQ(temporaries_under(study), 1) << "the killed run left no temporary: the table fit under the limit";
  // A temporary of a live writer (this test) is left alone.
  const fs::path live = study / "cells" / ("g0_r0.json.tmp." + std::to_string(::getpid()) + ".0");
  std::ofstream(live) << "{";
  const testing::CommandResult resumed = testing::run_command(run_line(path));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("2 resumed from disk"), std::string::npos) << resumed.output;
  EXPECT_EQ(temporaries_under(study), 1);
  EXPECT_TRUE(fs::exists(live));
}

TEST_F(HostileUse, MergeRefusesToWriteIntoAShard) {
  // `merge --out SHARD/scenario.json` destroyed the shard before.
  const fs::path shard = run_tiny("shard");
  const std::string before = contents(shard / "scenario.json");
  for (const fs::path& out : {shard / "scenario.json", shard / "cells" / "new.json", shard / "table.json"}) {
    expect_refused(stobench("merge " + shell_quote(shard.string() + "/") + " --out " + shell_quote(out.string())),
                   {"--out " + out.string() + " is inside shard directory " + shard.string()});
  }
  EXPECT_EQ(contents(shard / "scenario.json"), before);
  EXPECT_FALSE(fs::exists(shard / "cells" / "new.json"));
  EXPECT_EQ(merge({shard}).exit_code, 0);
}

// One study directory, one scenario.

/// Starts `stobench run` on a scenario into out, on one thread.
pid_t start_run(const std::string& scenario, const fs::path& out) {
  const pid_t child = ::fork();
  if (child == 0) {
    ::execl(kStobenchBinary.c_str(), kStobenchBinary.c_str(), "run", scenario.c_str(), "--out", out.c_str(),
            "--threads", "1", "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return child;
}

/// Waits (at most a minute) until cells holds count finished cells.
bool wait_for_cells(const fs::path& cells, long count) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    long n = 0;
    if (fs::exists(cells)) {
      for (const auto& e : fs::directory_iterator(cells)) n += e.path().extension() == ".json";
    }
    if (n >= count) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST_F(HostileUse, ASecondRunOnAStudyInUseIsRefusedWithTheHoldersPid) {
  // Two versions of one study started together on one --out mixed their rows before (the table's
  // scenario said alpha = 20, its rows were alpha = 2).
  nlohmann::json version_a = tiny_study("shared");
  version_a["seeds"]["count"] = 2000;
  version_a["sampling"] = {{"delta", 1e-5}, {"duration", 1.0}};
  nlohmann::json version_b = version_a;
  version_b["estimators"][0]["params"]["alpha"] = 2;
  const std::string a = write("a.json", version_a.dump()), b = write("b.json", version_b.dump());
  const fs::path study = dir_ / "out" / "shared";
  // 2000 cells of 1e5 samples: it holds the study's lock for many seconds.
  const pid_t holder = start_run(a, dir_ / "out");
  ASSERT_GT(holder, 0);
  ASSERT_TRUE(wait_for_cells(study / "cells", 1));
  const std::string in_use = study.string() + " is in use by another stobench run (pid " + std::to_string(holder) + ")";
  expect_refused(testing::run_command(run_line(b)), {in_use}, 1);
  expect_refused(testing::run_command(run_line(a)), {in_use}, 1);  // the same version waits its turn too
  ::kill(holder, SIGKILL);
  int status = 0;
  ::waitpid(holder, &status, 0);
  // The lock died with its holder; the directory still holds version a.
  expect_refused(testing::run_command(run_line(b)), {study.string() + " holds the results of a different version"});
  // Deleting scenario.json does not make a's cells b's: "N resumed" and a's rows under b before.
  fs::remove(study / "scenario.json");
  expect_refused(testing::run_command(run_line(b)),
                 {"/cells/g0_r", ": $.fingerprint: ", "the cell ran another version of the scenario"});
  EXPECT_FALSE(fs::exists(study / "table.json"));
}

TEST_F(HostileUse, MergeRefusesCellsOfAnotherVersionAndAnEditedScenario) {
  run_tiny("versions");
  nlohmann::json other = tiny_study("versions");
  other["estimators"][0]["params"]["alpha"] = 2;
  fs::rename(dir_ / "out", dir_ / "first");
  const fs::path other_study = run_study_file(other);
  const fs::path first = dir_ / "first" / "versions";
  fs::copy_file(other_study / "cells" / "g0_r1.json", first / "cells" / "g0_r1.json",
                fs::copy_options::overwrite_existing);
  expect_refused(merge({first}), {(first / "cells" / "g0_r1.json").string() + ": $.fingerprint: "});
  // scenario.json edited by hand, its fingerprint kept.
  nlohmann::json recorded = read_json_file((other_study / "scenario.json").string());
  recorded["estimators"][0]["params"]["alpha"] = 3;
  std::ofstream(other_study / "scenario.json") << recorded.dump();
  expect_refused(merge({other_study}), {(other_study / "scenario.json").string() + ": $.fingerprint: ",
                                        "the file was edited after stobench wrote it"});
  EXPECT_FALSE(fs::exists(dir_ / "t.json"));
}

// Limits, checked before anything runs.

TEST_F(HostileUse, ATruthSubstepTooSmallIsRefusedWithItsNumbers) {
  // 1e-15 overflowed the int substep count and silently ran the coarsest truth; 1e-11 ran for
  // hours (1e6 RK4 steps per sample) and ignored SIGTERM.
  nlohmann::json study = tiny_study("substep");
  study["sampling"] = {{"delta", 1e-5}, {"duration", 1.5}, {"truth_max_substep", 1e-15}};
  const std::string tiny_step = write("tiny_step.json", study.dump());
  expect_refused(testing::run_command(run_line(tiny_step)),
                 {tiny_step + ": $.sampling: truth_max_substep 1e-15 makes 1e+10 RK4 steps per sample interval "
                              "(delta 1e-05), more than 1e+07; increase truth_max_substep"});
  study["sampling"]["truth_max_substep"] = 1e-11;
  const std::string small_step = write("small_step.json", study.dump());
  expect_refused(testing::run_command(run_line(small_step)),
                 {small_step + ": $.sampling: 1.5e+05 samples × 1e+06 RK4 steps each make 1.5e+11 truth steps per "
                               "cell (about 12.1 h), more than 1e+10"});
  EXPECT_TRUE(fs::is_empty(dir_ / "out"));
}

TEST_F(HostileUse, ACellTooLargeForTheMachineIsRefusedBeforeItStarts) {
  // 9.9e8 samples passed the 1e9-sample cap and needed about 113 GB (114 B per sample, measured),
  // and its two replicates stepped together 80 B more: their block's samples (the time and 4
  // lanes of y and u, as aligned).
  nlohmann::json study = tiny_study("huge_cell");
  study["sampling"] = {{"delta", 1e-9}, {"duration", 0.99}, {"truth_max_substep", 1e-9}};
  const std::string path = write("huge_cell.json", study.dump());
  const testing::CommandResult r = testing::run_command(run_line(path) + " --threads 1");
  expect_refused(r, {"huge_cell: a cell of 9.9e+08 samples needs about 192 GB (194 B per sample), 1 at once 192 GB, "
                     "more than this machine's"});
  EXPECT_FALSE(fs::exists(dir_ / "out" / "huge_cell" / "cells"));
}

TEST_F(HostileUse, AStudyOfTooManyCellsIsRefused) {
  // 1e5 grid points × 1e6 seeds were not refused and hung checking cell files.
  nlohmann::json study = tiny_study("many");
  study["seeds"]["count"] = 1000000;
  study["sweep"] = {{"sampling.duration", {{"from", 0.05}, {"to", 0.06}, {"count", 100000}}}};
  const std::string path = write("many.json", study.dump());
  expect_refused(testing::run_command(run_line(path)),
                 {path + ": $.seeds: 100000 grid points × 1000000 seeds make 1e+11 cells, more than 1000000"});
}

// Signals.

/// Two cells of 2e6 samples each (about 1 s each on one idle core, measured), each simulating its
/// own truth: with jitter the seed moves the sampling instants, so the cells share no truth (with a
/// shared one, the second cell is only its estimator's steps, some 30 ms, over before a signal).
nlohmann::json long_cells_study(const std::string& name) {
  nlohmann::json study = tiny_study(name);
  study["sampling"] = {{"delta", 1e-5}, {"duration", 20.0}};
  study["measurement"] = {{"jitter", 0.1}};
  study["estimators"].erase(1);
  return study;
}

/// Waits for the child and returns its exit code (-1 if it did not exit).
int exit_code_of(pid_t child) {
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_F(HostileUse, SigtermStopsTheCellInProgressWithCode143KeepingTheFinishedOnes) {
  // SIGTERM exited 130, SIGINT's code, and waited for the cell in progress (about 2 s), before.
  const std::string path = write("term.json", long_cells_study("term").dump());
  const pid_t child = start_run(path, dir_ / "out");
  ASSERT_GT(child, 0);
  const fs::path study = dir_ / "out" / "term";
  ASSERT_TRUE(wait_for_cells(study / "cells", 1));  // the second cell is running now
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto sent = std::chrono::steady_clock::now();
  ::kill(child, SIGTERM);
  EXPECT_EQ(exit_code_of(child), 143);
  // The cell in progress has about 0.95 s to go (more under the sanitizers); the stop request is
  // seen every 4096 samples (StopRequest::kSamplesBetweenChecks), a few milliseconds, so half a
  // second leaves room for a loaded machine and still fails if the cell is waited for.
  EXPECT_LT(std::chrono::steady_clock::now() - sent, std::chrono::milliseconds(500))
      << "SIGTERM waited for the cell in progress";
  EXPECT_FALSE(fs::exists(study / "table.json"));
  const testing::CommandResult resumed = testing::run_command(run_line(path));
  EXPECT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("1 resumed from disk, 1 run"), std::string::npos) << resumed.output;
}

TEST_F(HostileUse, ASecondSigintStopsAtOnceKeepingTheFinishedCells) {
  // Two SIGINTs did nothing until the cell in progress ended, before.
  const std::string path = write("twice.json", long_cells_study("twice").dump());
  const pid_t child = start_run(path, dir_ / "out");
  ASSERT_GT(child, 0);
  const fs::path cells = dir_ / "out" / "twice" / "cells";
  ASSERT_TRUE(wait_for_cells(cells, 1));  // the second cell is running now
  ::kill(child, SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto second = std::chrono::steady_clock::now();
  ::kill(child, SIGINT);
  EXPECT_EQ(exit_code_of(child), 130);
  EXPECT_LT(std::chrono::steady_clock::now() - second, std::chrono::milliseconds(1000))
      << "the second SIGINT waited for the cell in progress (about 2 s)";
  long finished = 0;
  for (const auto& e : fs::directory_iterator(cells)) finished += e.path().extension() == ".json";
  EXPECT_EQ(finished, 1);
}

}  // namespace
}  // namespace stobench
