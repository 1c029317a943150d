// stobench slurm against a stand-in for sbatch that records its arguments. The batch scripts name
// everything by absolute path, so a copy run from another directory (Slurm runs a copy from its
// spool directory) runs its shard, and the merge script joins the shards into the table a single
// machine writes. tests/cluster/slurm_study_test.sh runs the same against a real Slurm.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/study/result_table.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;
using testing::shell_quote;

const std::string kScenario = std::string(STOBENCH_SOURCE_DIR) + "/tests/cluster/small_study.json";
const std::string kStudy = "cluster_small_study";

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// A directory with bin/sbatch: it appends its arguments to sbatch.log as one line and prints the
/// job ids 101, 102, ... as `sbatch --parsable` does (id;cluster), or fails with exit_code.
fs::path fake_slurm(const std::string& name, int exit_code = 0) {
  const fs::path base = fs::temp_directory_path() / ("stobench_slurm_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base / "bin");
  const std::string log = shell_quote((base / "sbatch.log").string());
  std::ofstream(base / "bin" / "sbatch") << "#!/bin/bash\n"
                                         << "printf '%s\\n' \"$*\" >> " << log << "\n"
                                         << "if [ " << exit_code << " -ne 0 ]; then echo 'sbatch: error: Batch job "
                                         << "submission failed' >&2; exit " << exit_code << "; fi\n"
                                         << "echo \"$((100 + $(wc -l < " << log << ")));cluster\"\n";
  fs::permissions(base / "bin" / "sbatch", fs::perms::owner_all);
  return base;
}

/// stobench slurm run in base, with a copy of the scenario and the output named relatively there.
testing::CommandResult submit(const fs::path& base, const std::string& arguments) {
  fs::copy_file(kScenario, base / "study.json", fs::copy_options::overwrite_existing);
  return testing::run_command("cd " + shell_quote(base.string()) + " && PATH=" + shell_quote((base / "bin").string()) +
                              ":\"$PATH\" " + std::string(STOBENCH_BINARY) + " slurm study.json --out out " +
                              arguments);
}

std::vector<std::string> lines_of(const fs::path& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(SlurmCommand, SubmitsTheArrayThenAMergeThatDependsOnIt) {
  const fs::path base = fake_slurm("submit");
  const testing::CommandResult r = submit(base, "--shards 3 -- --time=5 --partition=short");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "submitted job array 101 (tasks 0-2 of 3 shards) and merge job 102")) << r.output;
  const std::vector<std::string> calls = lines_of(base / "sbatch.log");
  ASSERT_EQ(calls.size(), 2u);
  const std::string slurm_dir = (base / "out" / "slurm").string();
  for (const std::string& part : {std::string("--parsable"), std::string("--array=0-2"), std::string("--time=5"),
                                  std::string("--partition=short"), slurm_dir + "/" + kStudy + ".array.sh"}) {
    EXPECT_TRUE(has(calls[0], part)) << part << " not in " << calls[0];
  }
  for (const std::string& part : {std::string("--dependency=afterok:101"), std::string("--kill-on-invalid-dep=yes"),
                                  std::string("--time=5"), slurm_dir + "/" + kStudy + ".merge.sh"}) {
    EXPECT_TRUE(has(calls[1], part)) << part << " not in " << calls[1];
  }
  EXPECT_FALSE(has(calls[1], "--array")) << calls[1];
  fs::remove_all(base);
}

TEST(SlurmCommand, ItsScriptsRunFromAnotherDirectoryAndMergeIntoTheSingleMachineTable) {
  const fs::path base = fake_slurm("scripts");
  // The inputs of run go to every shard: here the traced cells and their stride.
  const std::string traces = " --traces g0_r0,g1_r2 --trace-stride 5";
  ASSERT_EQ(submit(base, "--shards 3" + traces).exit_code, 0);
  // As Slurm does: a copy of each script in a spool directory, run from there.
  const fs::path spool = base / "spool";
  fs::create_directories(spool);
  fs::copy_file(base / "out" / "slurm" / (kStudy + ".array.sh"), spool / "array_script");
  fs::copy_file(base / "out" / "slurm" / (kStudy + ".merge.sh"), spool / "merge_script");
  for (int task = 0; task < 3; ++task) {
    const testing::CommandResult r = testing::run_command(
        "cd " + shell_quote(spool.string()) + " && SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash array_script");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(has(r.output, "2 cells in this shard, 0 resumed from disk, 2 run")) << r.output;
  }
  const testing::CommandResult merged =
      testing::run_command("cd " + shell_quote(spool.string()) + " && bash merge_script");
  ASSERT_EQ(merged.exit_code, 0) << merged.output;

  const fs::path single = base / "single";
  ASSERT_EQ(testing::run_command(std::string(STOBENCH_BINARY) + " run " + shell_quote(kScenario) + " --out " +
                                 shell_quote(single.string()) + " --quiet" + traces)
                .exit_code,
            0);
  const fs::path table = base / "out" / kStudy / "table.json";
  EXPECT_EQ(load_table(table.string()).at("rows").dump(),
            load_table((single / kStudy / "table.json").string()).at("rows").dump());
  EXPECT_EQ(read_text(base / "out" / kStudy / "table.md"), table_markdown(load_table(table.string())));
  EXPECT_TRUE(has(merged.output, "gathered the traces of 2 cell(s) in " + (base / "out" / kStudy / "traces").string()))
      << merged.output;
  for (const std::string cell : {"g0_r0.csv", "g1_r2.csv"}) {
    const std::string trace = read_text(base / "out" / kStudy / "traces" / cell);
    EXPECT_FALSE(trace.empty()) << cell;
    EXPECT_EQ(trace, read_text(single / kStudy / "traces" / cell)) << cell;
  }
  fs::remove_all(base);
}

TEST(SlurmCommand, TasksRestrictsTheArrayToTheTasksToRerun) {
  const fs::path base = fake_slurm("tasks");
  ASSERT_EQ(submit(base, "--shards 3 --tasks 1").exit_code, 0);
  const std::vector<std::string> calls = lines_of(base / "sbatch.log");
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_TRUE(has(calls[0], "--array=1 ")) << calls[0];
  fs::remove_all(base);
}

TEST(SlurmCommand, TasksOutsideTheShardsAreRefusedBeforeAnythingIsSubmitted) {
  const fs::path base = fake_slurm("bad_tasks");
  for (const char* tasks : {"3", "0-3", "2-1", "1,,2", "a", "0-2%x", "%2", "99999999999"}) {
    const testing::CommandResult r = submit(base, std::string("--shards 3 --tasks ") + shell_quote(tasks));
    EXPECT_EQ(r.exit_code, 2) << tasks << "\n" << r.output;
    EXPECT_TRUE(has(r.output, std::string("--tasks ") + tasks + ": ")) << r.output;
    EXPECT_TRUE(has(r.output, "give tasks 0 to 2 as sbatch --array does")) << r.output;
  }
  EXPECT_FALSE(fs::exists(base / "sbatch.log"));
  ASSERT_EQ(submit(base, "--shards 3 --tasks 0-2:2%1").exit_code, 0);  // a step and a limit are Slurm's too
  fs::remove_all(base);
}

TEST(SlurmCommand, MoreShardsThanCellsOrABadInputOfTheScenarioIsRefusedBeforeAnythingIsSubmitted) {
  const fs::path base = fake_slurm("refused_early");
  for (const auto& [arguments, message] :
       {std::pair{"--shards 7", "--shards 7: study cluster_small_study has 6 cells; use at most 6 shards"},
        std::pair{"--shards 3 --traces g0_r3", "--traces: cell g0_r3 is not in study \"cluster_small_study\""}}) {
    const testing::CommandResult r = submit(base, arguments);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_TRUE(has(r.output, message)) << r.output;
  }
  EXPECT_FALSE(fs::exists(base / "sbatch.log"));
  fs::remove_all(base);
}

TEST(SlurmCommand, AFailedSbatchIsAnErrorAndNoMergeIsSubmitted) {
  const fs::path base = fake_slurm("refused", 1);
  const testing::CommandResult r = submit(base, "--shards 3");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r.output, "Batch job submission failed")) << r.output;  // sbatch's own message
  EXPECT_TRUE(has(r.output, "stobench: slurm failed: sbatch failed (exit code 1)")) << r.output;
  EXPECT_EQ(lines_of(base / "sbatch.log").size(), 1u);
  fs::remove_all(base);
}

TEST(SlurmCommand, NoSbatchOnThePathSaysSo) {
  const fs::path base = fake_slurm("missing");
  fs::remove(base / "bin" / "sbatch");
  const testing::CommandResult r = testing::run_command(
      "PATH=" + shell_quote((base / "bin").string()) + " " + std::string(STOBENCH_BINARY) + " slurm " +
      shell_quote(kScenario) + " --shards 3 --out " + shell_quote((base / "out").string()));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r.output, "sbatch not found")) << r.output;
  fs::remove_all(base);
}

}  // namespace
}  // namespace stobench
