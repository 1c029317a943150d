// Every subcommand rejects a bad command line with a message and exit code 2, never a stack
// trace or an abort.

#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "bench/io/provenance.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

struct BadCommandLine {
  const char* arguments;
  const char* message;  ///< a fragment the message must contain
  /// What gtest prints for the case (ctest -N, a failure) instead of its bytes.
  friend void PrintTo(const BadCommandLine& c, std::ostream* os) { *os << "stobench " << c.arguments; }
};

class CommandLine : public ::testing::TestWithParam<BadCommandLine> {};

TEST_P(CommandLine, BadArgumentsExitWithCodeTwoAndAMessage) {
  const BadCommandLine& c = GetParam();
  const testing::CommandResult r = testing::run_command(std::string(STOBENCH_BINARY) + " " + c.arguments);
  EXPECT_EQ(r.exit_code, 2) << c.arguments << "\n" << r.output;
  EXPECT_NE(r.output.find(c.message), std::string::npos) << c.arguments << "\n" << r.output;
  EXPECT_EQ(r.output.find("terminate called"), std::string::npos) << r.output;
}

const std::string kScenario = std::string(STOBENCH_SOURCE_DIR) + "/bench/scenarios/paper_example.json";

INSTANTIATE_TEST_SUITE_P(
    EverySubcommand, CommandLine,
    ::testing::Values(
        BadCommandLine{"", "A subcommand is required"},
        BadCommandLine{"frobnicate", "unknown command \"frobnicate\"; the commands are: "},
        BadCommandLine{"paper --bogus", "--bogus"},
        BadCommandLine{"paper --delta abc", "Could not convert: --delta = abc"},
        BadCommandLine{"paper --delta -1", "sampling.delta must be a finite number > 0"},
        BadCommandLine{"paper --estimators luenberger,nope", "unknown estimator \"nope\""},
        BadCommandLine{"theorem2 --deltas 1e-3", "at least two"}, BadCommandLine{"discretizations --bogus", "--bogus"},
        BadCommandLine{"run", "scenario is required"}, BadCommandLine{"run /no/such/file.json", "File does not exist"},
        BadCommandLine{"run /etc/hostname", "not valid JSON"}, BadCommandLine{"validate", "files is required"},
        BadCommandLine{"validate /no/such/file.json", "/no/such/file.json: cannot open the file"},
        BadCommandLine{"merge /tmp --out /tmp/never.json", "not a study directory"},
        BadCommandLine{"merge --out /tmp/never.json", "shards is required"},
        BadCommandLine{"report /etc/hostname", "not valid JSON"}, BadCommandLine{"slurm", "scenario is required"},
        BadCommandLine{"slurm /no/such/file.json --shards 2 --out /tmp/never", "File does not exist"},
        BadCommandLine{"slurm /etc/hostname --shards 0 --out /tmp/never",
                       "--shards: Value 0 not in range 1 to 1000000"},
        BadCommandLine{"slurm /etc/hostname --shards 2 --out /tmp/never", "not valid JSON"},
        BadCommandLine{"list --bogus", "--bogus"},
        BadCommandLine{"identify /no/such/log.csv --model stribeck --out /tmp/never.json", "cannot be opened"},
        BadCommandLine{"simulate-log nonsense --out /tmp/never.csv", "nonsense"},
        BadCommandLine{"stick-slip --law nonsense", "nonsense"},
        BadCommandLine{"tune /no/such/file.json --estimator x --params a", "File does not exist"}),
    [](const ::testing::TestParamInfo<BadCommandLine>& info) { return "case" + std::to_string(info.index); });

TEST(CommandLine, ShardMustBeIOfN) {
  const testing::CommandResult r = testing::run_command(
      std::string(STOBENCH_BINARY) + " run " + testing::shell_quote(kScenario) + " --shard 3/2 --out /tmp/never");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--shard expects i/N"), std::string::npos) << r.output;
}

TEST(CommandLine, VersionNamesTheProjectVersionAndTheCommit) {
  const testing::CommandResult r = testing::run_command(std::string(STOBENCH_BINARY) + " --version");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.rfind(std::string("stobench ") + build_version() + " (commit " + build_git_commit() + ", ", 0), 0u)
      << r.output;
  EXPECT_NE(std::string(build_version()), "");
}

TEST(CommandLine, HelpExitsZero) {
  EXPECT_EQ(testing::run_command(std::string(STOBENCH_BINARY) + " --help").exit_code, 0);
  EXPECT_EQ(testing::run_command(std::string(STOBENCH_BINARY) + " run --help").exit_code, 0);
}

}  // namespace
}  // namespace stobench
