// The published tables of results/studies/ are what the code computes today: a fresh run of each
// short built-in study gives rows byte-identical to the committed table (scripts/demo.sh
// regenerates them; a change of the numbers without regenerating fails here).

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "bench/io/json_document.h"
#include "bench/study/result_table.h"
#include "bench/study/scenario.h"
#include "bench/study/study_runner.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

class PublishedTable : public ::testing::TestWithParam<std::string> {};

TEST_P(PublishedTable, AFreshRunGivesTheCommittedRows) {
  const std::string study = GetParam();
  const fs::path source(STOBENCH_SOURCE_DIR);
  const fs::path committed = source / "results/studies" / study / "table.json";
  ASSERT_TRUE(fs::exists(committed)) << committed << " is missing: run scripts/demo.sh";
  const std::string scenario_path = (source / "bench/scenarios" / (study + ".json")).string();
  const Scenario scenario = parse_scenario(read_json_file(scenario_path), scenario_path);
  const fs::path out = fs::temp_directory_path() / ("stobench_published_" + study + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  StudyOptions options;
  options.out_dir = out.string();
  options.threads = 2;
  const StudyOutcome outcome = run_study(scenario, options);
  ASSERT_FALSE(outcome.table_path.empty());
  const nlohmann::json fresh = load_table(outcome.table_path), published = load_table(committed.string());
  EXPECT_EQ(fresh.at("scenario").dump(), published.at("scenario").dump()) << "the scenario changed since " << committed;
  EXPECT_EQ(fresh.at("rows").dump(), published.at("rows").dump())
      << "the numbers changed since " << committed << " was published: regenerate results/ with scripts/demo.sh";
  fs::remove_all(out);
}

// The short studies: the noise-free paper example, a sweep with friction mismatch, and a noisy
// Monte Carlo sweep (which also checks that the seeded noise is the same on this machine).
INSTANTIATE_TEST_SUITE_P(ShortStudies, PublishedTable,
                         ::testing::Values("paper_example", "friction_mismatch_stribeck", "noise_sensitivity"));

}  // namespace
}  // namespace stobench
