// scenario_errors (`stobench validate`): every error of a scenario at once, through the reader `run` uses.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "bench/io/json_document.h"
#include "bench/study/scenario.h"
#include "tests/bench/study/minimal_scenario.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = fs::path(STOBENCH_SOURCE_DIR);

/// The minimal scenario with a second, labelled observer: each estimator is a section of its own.
nlohmann::json two_observer_scenario() {
  nlohmann::json j = testing::minimal_scenario();
  j["estimators"].push_back(
      {{"name", "super_twisting"}, {"label", "second"}, {"params", {{"alpha", 20}, {"lambda", 17}}}});
  return j;
}

/// The messages that name path (as "<source>: <path>: ..." or "<source> (grid point G): <path>: ...").
std::vector<std::string> naming(const std::vector<std::string>& messages, const std::string& path) {
  std::vector<std::string> out;
  for (const std::string& m : messages) {
    if (m.find(path + ": ") != std::string::npos) out.push_back(m);
  }
  return out;
}

std::string listing(const std::vector<std::string>& messages) {
  std::string out;
  for (const std::string& m : messages) out += "\n  " + m;
  return out;
}

TEST(ScenarioErrors, AValidScenarioHasNone) {
  EXPECT_TRUE(scenario_errors(two_observer_scenario(), "inline").empty())
      << listing(scenario_errors(two_observer_scenario(), "inline"));
}

TEST(ScenarioErrors, ListTheFirstErrorOfEveryIndependentSectionOnce) {
  nlohmann::json j = two_observer_scenario();
  j["descripton"] = "a typo at the top level";
  j["controller"] = {{"type", "twistting"}};
  j["measurement"] = {{"noise", {{"kind", "gaussian"}, {"std", -0.01}}}};
  j["disturbance"] = {{"bias", 1}, {"amplitud", 1}};
  j["metrics"] = {{"position_band", -1}};
  j["seeds"] = {{"base", 1}, {"count", 0}};
  j["estimators"][0]["parms"] = nlohmann::json::object();  // read by the reader: a typo
  j["estimators"][1]["params"]["alpha"] = -20;             // checked when the estimator is built
  j["sweep"] = {{"sampling.delat", {1e-4, 1e-3}}};
  const std::vector<std::string> errors = scenario_errors(j, "inline");
  const std::vector<std::string> paths = {
      "$.descripton",           "$.controller.type",       "$.measurement.noise.std",
      "$.disturbance.amplitud", "$.metrics.position_band", "$.seeds.count",
      "$.estimators[0].parms",  "$.estimators[1]",         "$.sweep[\"sampling.delat\"]"};
  for (const std::string& path : paths) EXPECT_EQ(naming(errors, path).size(), 1u) << path << listing(errors);
  EXPECT_EQ(errors.size(), paths.size()) << listing(errors);
  // The first is the one `run` reports.
  try {
    parse_scenario(j, "inline");
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    ASSERT_FALSE(errors.empty());
    EXPECT_EQ(errors.front(), e.what());
  }
}

TEST(ScenarioErrors, WhatASectionWithAnErrorLeftUnreadIsNotCheckedAgain) {
  // An unknown plant: the controller and the estimators cannot be built for it, and are not reported.
  // A bad duration: the metrics' window is a time of the run, and is not checked against it.
  nlohmann::json j = two_observer_scenario();
  j["plant"] = {{"type", "pendulumm"}};
  j["sampling"]["duration"] = -1;
  j["metrics"] = {{"window", {0.5, 2.0}}};
  j["estimators"][1]["params"]["alpha"] = -20;
  const std::vector<std::string> errors = scenario_errors(j, "inline");
  EXPECT_EQ(naming(errors, "$.plant.type").size(), 1u) << listing(errors);
  EXPECT_EQ(naming(errors, "$.sampling.duration").size(), 1u) << listing(errors);
  EXPECT_EQ(errors.size(), 2u) << listing(errors);
}

TEST(ScenarioErrors, ListAnErrorOfTheBaseScenarioOnceAndOneOfASweptValueAtItsGridPoint) {
  nlohmann::json j = two_observer_scenario();
  j["measurement"] = {{"noise", {{"kind", "gaussian"}, {"std", -0.01}}}};
  j["sweep"] = {{"sampling.delta", {1e-4, -1e-3, -2e-3}}};
  const std::vector<std::string> errors = scenario_errors(j, "inline");
  EXPECT_EQ(naming(errors, "$.measurement.noise.std").size(), 1u) << listing(errors);
  ASSERT_EQ(naming(errors, "$.sampling.delta").size(), 1u) << listing(errors);
  EXPECT_NE(naming(errors, "$.sampling.delta").front().find("inline (grid point 1): $.sampling.delta"),
            std::string::npos)
      << listing(errors);
  EXPECT_EQ(errors.size(), 2u) << listing(errors);
}

TEST(ScenarioErrors, EveryBadScenarioOfTheCorpusHasTheErrorRunReportsFirst) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "tests/data/bad_scenarios")) {
    const std::string file = entry.path().string();
    std::string run_error;
    try {
      load_scenario(file);
    } catch (const std::invalid_argument& e) {
      run_error = e.what();
    }
    ASSERT_FALSE(run_error.empty()) << file << " was accepted";
    if (entry.path().filename() == "not_json.json") continue;  // read_json_file's error, before any section
    const std::vector<std::string> errors = scenario_errors(read_json_file(file), file);
    ASSERT_FALSE(errors.empty()) << file;
    EXPECT_EQ(errors.front(), run_error) << file << listing(errors);
    ++count;
  }
  EXPECT_GT(count, 20);
}

TEST(ValidateCommand, ListsBothErrorsOfAFileAndPassesEveryBuiltInScenario) {
  const std::string bad = (kSource / "tests/data/bad_scenarios/two_independent_errors.json").string();
  std::string command = std::string(STOBENCH_BINARY) + " validate " + testing::shell_quote(bad);
  std::vector<std::string> built_in;
  for (const auto& entry : fs::directory_iterator(kSource / "bench/scenarios")) {
    if (entry.path().extension() != ".json") continue;
    built_in.push_back(entry.path().string());
    command += " " + testing::shell_quote(entry.path().string());
  }
  ASSERT_GT(built_in.size(), 5u);
  const testing::CommandResult r = testing::run_command(command);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(bad + ": 2 errors"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(bad + ": $.measurement.noise.std: expected a number > 0"), std::string::npos) << r.output;
  EXPECT_NE(
      r.output.find(bad + ": $.estimators[0]: (super_twisting) super_twisting.alpha[0] must be a finite number > 0"),
      std::string::npos)
      << r.output;
  for (const std::string& file : built_in) EXPECT_NE(r.output.find(file + ": valid ("), std::string::npos) << r.output;
  EXPECT_NE(
      r.output.find("stobench: error: 1 of " + std::to_string(built_in.size() + 1) + " scenario files has errors"),
      std::string::npos)
      << r.output;

  const testing::CommandResult valid =
      testing::run_command(std::string(STOBENCH_BINARY) + " validate " + testing::shell_quote(built_in.front()));
  EXPECT_EQ(valid.exit_code, 0) << valid.output;
}

}  // namespace
}  // namespace stobench
