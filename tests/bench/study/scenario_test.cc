#include "bench/study/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>

#include "bench/io/json_reader.h"
#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "tests/bench/study/minimal_scenario.h"
#include "tests/bench/study/scenario_error.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;
const fs::path kBadScenarios = fs::path(STOBENCH_SOURCE_DIR) / "tests/data/bad_scenarios";

using testing::minimal_scenario;

struct BadCase {
  const char* file;
  const char* path;     ///< the JSON path the message must name
  const char* message;  ///< and a fragment of what it must say
  /// What gtest prints for the case (ctest -N, a failure) instead of its bytes.
  friend void PrintTo(const BadCase& c, std::ostream* os) { *os << c.file; }
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, IsRejectedWithItsJsonPath) {
  const BadCase& c = GetParam();
  const std::string file = (kBadScenarios / c.file).string();
  try {
    load_scenario(file);
    FAIL() << c.file << " was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(c.path), std::string::npos) << what;
    EXPECT_NE(what.find(c.message), std::string::npos) << what;
    EXPECT_NE(what.find(c.file), std::string::npos) << what;  // the file is named too
  }
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, BadScenario,
    ::testing::Values(
        BadCase{"wrong_type_delta.json", "$.sampling.delta", "expected a number, got a string \"fast\""},
        BadCase{"negative_delta.json", "$.sampling.delta", "expected a number > 0"},
        BadCase{"unknown_key_typo.json", "$.sampling.durration", "did you mean \"duration\"?"},
        BadCase{"missing_sampling.json", "$.sampling", "missing; this field is required"},
        BadCase{"unknown_estimator.json", "$.estimators[0].name", "did you mean \"super_twisting\"?"},
        BadCase{"empty_sweep.json", "$.sweep[\"sampling.delta\"]", "empty sweep"},
        BadCase{"sweep_unknown_path.json", "$.sweep[\"sampling.delat\"]", "did you mean \"sampling.delta\"?"},
        BadCase{"negative_gain.json", "$.estimators[0]", "super_twisting.alpha[0] must be a finite number > 0"},
        BadCase{"wrong_dimension.json", "$.initial_state", "expected q and qdot of 1 coordinates"},
        BadCase{"bad_schema.json", "$.schema", "stobench/scenario/v1"},
        BadCase{"unknown_plant.json", "$.plant.type", "did you mean \"pendulum\"?"},
        BadCase{"no_estimators.json", "$.estimators", "non-empty array"},
        BadCase{"duplicate_labels.json", "$.estimators[1].label", "duplicate label"},
        BadCase{"bad_sweep_value_in_grid.json", "(grid point 1): $.sampling.delta", "expected a number > 0"},
        BadCase{"unknown_friction_law.json", "$.plant.friction.law", "did you mean \"stribeck\"?"},
        BadCase{"bad_friction_value.json", "$.plant.friction",
                "friction.static_friction must be finite and >= friction.coulomb"},
        BadCase{"arm_mixed_laws.json", "$.plant.friction[1].law", "every joint must have the same law"},
        BadCase{"unknown_controller.json", "$.controller.type", "did you mean \"twisting\"?"},
        BadCase{"bad_chirp.json", "$.controller.sweep_time", "expected a number > 0"},
        BadCase{"unknown_noise_kind.json", "$.measurement.noise.kind", "did you mean \"gaussian\"?"},
        BadCase{"negative_noise_std.json", "$.measurement.noise.std", "expected a number > 0"},
        BadCase{"bad_jitter.json", "$.measurement", "sensor.jitter_fraction must be in [0, 0.5)"},
        BadCase{"quantization_both.json", "$.measurement.quantization", "exactly one of"},
        BadCase{"bad_disturbance.json", "$.disturbance.amplitud", "did you mean \"amplitude\"?"},
        BadCase{"bad_mismatch.json", "$.estimators[0].model.mismatch",
                "parameter_fraction must be a finite number > -1"},
        BadCase{"not_json.json", "not_json.json", "not valid JSON"}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      std::string name = info.param.file;
      return name.substr(0, name.find('.'));
    });

TEST(BadScenarioCommandLine, ExitsNonZeroNamingThePathAndWritesNothing) {
  const fs::path out = fs::temp_directory_path() / "stobench_bad_scenario_cli";
  fs::remove_all(out);
  for (const auto& entry : fs::directory_iterator(kBadScenarios)) {
    const testing::CommandResult r =
        testing::run_command(std::string(STOBENCH_BINARY) + " run " + testing::shell_quote(entry.path().string()) +
                             " --out " + testing::shell_quote(out.string()) + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << entry.path() << "\n" << r.output;
    EXPECT_NE(r.output.find("stobench: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(entry.path().filename().string()), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(out)) << "a rejected scenario wrote results";
}

TEST(Scenario, SweepIsTheCartesianProductWithTheLastAxisFastest) {
  nlohmann::json j = minimal_scenario();
  j["sweep"] = {{"estimators[0].params.alpha", {20, 30}},
                {"sampling.delta", {{"from", 1e-4}, {"to", 1e-2}, {"count", 3}, {"spacing", "log"}}}};
  const Scenario s = parse_scenario(j, "inline");
  ASSERT_EQ(s.grid.size(), 6u);
  EXPECT_EQ(s.grid[0].scenario["estimators"][0]["params"]["alpha"], 20);
  EXPECT_EQ(s.grid[0].scenario["sampling"]["delta"], 1e-4);
  EXPECT_EQ(s.grid[1].scenario["sampling"]["delta"].get<double>(), 1e-4 * std::pow(100.0, 0.5));
  EXPECT_EQ(s.grid[2].scenario["sampling"]["delta"], 1e-2);  // end points exact
  EXPECT_EQ(s.grid[3].scenario["estimators"][0]["params"]["alpha"], 30);
  EXPECT_FALSE(s.grid[0].scenario.contains("sweep"));
  ASSERT_EQ(s.grid[4].overrides.size(), 2u);
  EXPECT_EQ(s.grid[4].overrides[0].first, "estimators[0].params.alpha");
}

TEST(Scenario, ASweepAxisMayCarryItsNameAndUnitAndTheScenarioItsPositionUnit) {
  nlohmann::json j = minimal_scenario();
  j["units"] = {{"position", "rad"}};
  j["sweep"] = {{"sampling.delta", {{"values", {1e-4, 1e-3}}, {"label", "sampling interval"}, {"unit", "s"}}}};
  const Scenario s = parse_scenario(j, "inline");
  ASSERT_EQ(s.grid.size(), 2u);
  EXPECT_EQ(s.grid[1].scenario["sampling"]["delta"], 1e-3);
  EXPECT_EQ(s.source["sweep"]["sampling.delta"]["unit"], "s");  // kept for the figures and tables
}

TEST(Scenario, AxisMetadataAndUnitsAreChecked) {
  const auto rejects = [](nlohmann::json j, const std::string& path) {
    try {
      parse_scenario(j, "inline");
      ADD_FAILURE() << "accepted: " << j.dump();
    } catch (const JsonInputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  nlohmann::json both = minimal_scenario();
  both["sweep"] = {{"sampling.delta", {{"values", {1e-4}}, {"from", 1e-4}}}};
  rejects(both, "$.sweep[\"sampling.delta\"].values");
  nlohmann::json label = minimal_scenario();
  label["sweep"] = {{"sampling.delta", {{"values", {1e-4}}, {"label", 3}}}};
  rejects(label, "$.sweep[\"sampling.delta\"].label");
  nlohmann::json empty = minimal_scenario();
  empty["sweep"] = {{"sampling.delta", {{"values", nlohmann::json::array()}}}};
  rejects(empty, "$.sweep[\"sampling.delta\"].values");
  nlohmann::json units = minimal_scenario();
  units["units"] = {{"velocity", "rad/s"}};
  rejects(units, "$.units");
}

TEST(Scenario, TracesNameCellsOfTheStudyAndAreNotPartOfItsFingerprint) {
  nlohmann::json j = minimal_scenario();
  j["seeds"] = {{"base", 1}, {"count", 2}};
  j["sweep"] = {{"sampling.delta", {1e-4, 2e-4, 4e-4}}};
  const std::string untraced = parse_scenario(j, "inline").fingerprint;
  j["traces"] = {{"cells", {"g2_r1", "g0_r0"}}, {"stride", 5}};
  const Scenario s = parse_scenario(j, "inline");
  EXPECT_EQ(s.fingerprint, untraced);
  EXPECT_FALSE(s.source.contains("traces"));
  ASSERT_EQ(s.traces.cells.size(), 2u);
  EXPECT_TRUE(s.traces.contains({2, 1}));
  EXPECT_FALSE(s.traces.contains({1, 2}));
  EXPECT_EQ(s.traces.stride, 5);
  // Each refusal names its JSON path and says what a cell is or where the study ends.
  for (const auto& [traces, fragment] : std::vector<std::pair<nlohmann::json, std::string>>{
           {{{"cells", {"g3_r0"}}},
            "$.traces.cells[0]: cell g3_r0 is not in study \"minimal\": it has grid points 0..2"},
           {{{"cells", {"g0_r2"}}}, "replicates 0..1"},
           {{{"cells", {"g0_r0", "cell 1"}}}, "$.traces.cells[1]: \"cell 1\" is not a cell; name it g<G>_r<R>"},
           {{{"cells", {"g0_r0", "g0_r0"}}}, "$.traces.cells[1]: cell g0_r0 is named twice"},
           {{{"cells", {3}}}, "$.traces.cells[0]: expected a cell name"},
           {{{"cells", "g0_r0"}}, "$.traces.cells: expected a list"},
           {{{"cells", {"g0_r0"}}, {"stride", 0}}, "$.traces.stride"},
           {{{"cells", {"g0_r0"}}, {"every", 2}}, "$.traces.every"}}) {
    j["traces"] = traces;
    EXPECT_NE(testing::scenario_error(j).find(fragment), std::string::npos) << testing::scenario_error(j);
  }
  j["traces"] = {{"cells", {"g0_r0"}}};
  j["estimators"][0]["label"] = "a,b";
  EXPECT_NE(testing::scenario_error(j).find("cannot name a trace column"), std::string::npos)
      << testing::scenario_error(j);
}

TEST(Scenario, SweepPathsBecomeJsonPointers) {
  EXPECT_EQ(sweep_path_pointer("sampling.delta", "w").to_string(), "/sampling/delta");
  EXPECT_EQ(sweep_path_pointer("estimators[1].params.alpha", "w").to_string(), "/estimators/1/params/alpha");
  EXPECT_EQ(sweep_path_pointer("initial_state.q[0]", "w").to_string(), "/initial_state/q/0");
  for (const char* bad : {"", ".a", "a.", "a..b", "a[x]", "a[]", "a[1", "a/b"}) {
    EXPECT_THROW(sweep_path_pointer(bad, "w"), JsonInputError) << bad;
  }
}

TEST(Scenario, ReplicateSeedsAreSplitMix64) {
  // SplitMix64 seeded with 0 first returns 0xE220A8397B1DCDAF (Steele, Lea, Flood 2014).
  EXPECT_EQ(replicate_seed(0, 0), 0xE220A8397B1DCDAFull);
  EXPECT_NE(replicate_seed(1, 0), replicate_seed(1, 1));
}

TEST(Scenario, EveryExampleInTheRepositoryValidates) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(STOBENCH_SOURCE_DIR) / "bench/scenarios")) {
    if (entry.path().extension() != ".json") continue;
    EXPECT_NO_THROW(load_scenario(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GT(count, 0);
}

TEST(Scenario, IntegerFieldsAreIntegersAndLabelsAreNotEmpty) {
  const auto message = testing::scenario_error;
  // 1.0 is refused wherever an integer is expected, as seeds.base always refused it.
  nlohmann::json j = minimal_scenario();
  j["measurement"] = {{"delay_samples", 1.0}};
  EXPECT_NE(message(j).find("$.measurement.delay_samples: expected an integer in [0, 1000000], got a number 1.0"),
            std::string::npos)
      << message(j);
  j = minimal_scenario();
  j["seeds"] = {{"base", 1}, {"count", 2.0}};
  EXPECT_NE(message(j).find("$.seeds.count: expected an integer"), std::string::npos) << message(j);
  j = minimal_scenario();
  j["sampling"]["truth_min_substeps"] = 4.0;
  EXPECT_NE(message(j).find("$.sampling.truth_min_substeps: expected an integer"), std::string::npos);
  // A swept integer field stays an integer at every grid point; a fractional value is refused there.
  j = minimal_scenario();
  j["measurement"] = {{"delay_samples", 0}};
  j["sweep"] = {{"measurement.delay_samples", {0, 1, 2}}};
  const Scenario swept = parse_scenario(j, "inline");
  ASSERT_EQ(swept.grid.size(), 3u);
  EXPECT_TRUE(swept.grid[2].scenario.at("measurement").at("delay_samples").is_number_integer());
  EXPECT_EQ(swept.grid[2].scenario.at("measurement").at("delay_samples"), 2);
  j["sweep"] = {{"measurement.delay_samples", {0, 1.5}}};
  EXPECT_NE(message(j).find("(grid point 1): $.measurement.delay_samples: expected an integer"), std::string::npos)
      << message(j);
  // An empty label would be a blank row.
  j = minimal_scenario();
  j["estimators"][0]["label"] = "";
  EXPECT_NE(message(j).find("$.estimators[0].label: empty label"), std::string::npos) << message(j);
}

TEST(Scenario, TheWorkedExampleOfTheDocsValidatesAndRuns) {
  std::ifstream in(fs::path(STOBENCH_SOURCE_DIR) / "docs/scenario.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string doc = text.str();
  const std::size_t heading = doc.find("## Worked example: a mass on a spring");
  ASSERT_NE(heading, std::string::npos);
  const std::size_t open = doc.find("```json\n", heading) + 8, close = doc.find("```", open);
  const Scenario s = parse_scenario(nlohmann::json::parse(doc.substr(open, close - open)), "docs/scenario.md");
  const CellResult cell = run_cell(parse_case(s.grid[0].scenario, "docs/scenario.md"), 0, 0, s.base_seed);
  ASSERT_EQ(cell.estimators.size(), 3u);
  for (const EstimatorOutcome& e : cell.estimators) {
    // What the example's text promises: a velocity band above each estimator's noise floor (so it
    // converges), and the window's errors for every estimator.
    EXPECT_FALSE(e.diverged) << e.label;
    EXPECT_TRUE(e.velocity.convergence_time.has_value()) << e.label;
    ASSERT_TRUE(e.velocity_in_window.has_value()) << e.label;
    EXPECT_LT(e.velocity_in_window->rms, 0.2) << e.label;
  }
}

}  // namespace
}  // namespace stobench
