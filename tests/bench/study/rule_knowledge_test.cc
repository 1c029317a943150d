// Each tuning rule demands the knowledge keys it reads, and only those: a model-free Kalman filter
// needs no f+, a model-based observer no bound on |q''|; a missing key names the rule, the key and
// its JSON path. The lists of bench/registry/rule_knowledge.h are held to what the rules read.

#include "bench/registry/rule_knowledge.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "bench/registry/estimator_set.h"
#include "bench/registry/tuned_params.h"
#include "bench/study/case_spec.h"
#include "bench/study/scenario.h"
#include "tests/bench/study/scenario_error.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

bool listed(const std::vector<std::string_view>& keys, std::string_view key) {
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

/// Knowledge with only the rule's required keys set (each to 7, valid for every key but condition5_q,
/// which no rule requires); every other field keeps its default, f_plus and acceleration_bound 0.
ScenarioKnowledge required_only(const RuleKnowledge& needs) {
  ScenarioKnowledge k;
  k.delta = 1e-4;
  for (const KnowledgeKey& key : knowledge_keys()) {
    if (listed(needs.required, key.name)) k.*key.field = 7.0;
  }
  return k;
}

TEST(RuleKnowledge, EachRuleRunsOnItsRequiredKeysAloneAndFailsWithoutAnyOfThem) {
  for (std::string_view name : estimator_names()) {
    const RuleKnowledge needs = rule_knowledge(name);
    const ScenarioKnowledge k = required_only(needs);
    EXPECT_NO_THROW(tuned_params(name, k)) << name;
    for (std::string_view key : needs.required) {
      ScenarioKnowledge without = k;
      for (const KnowledgeKey& known : knowledge_keys()) {
        if (known.name == key) without.*known.field = 0.0;
      }
      EXPECT_THROW(tuned_params(name, without), std::invalid_argument) << name << " without " << key;
    }
  }
}

TEST(RuleKnowledge, AKeyARuleDoesNotListDoesNotChangeItsParameters) {
  // A key neither required nor optional is set to NaN: the rule must neither read it (the
  // parameters would be NaN or refused) nor check it.
  for (std::string_view name : estimator_names()) {
    const RuleKnowledge needs = rule_knowledge(name);
    const ScenarioKnowledge k = required_only(needs);
    const nlohmann::json expected = tuned_params(name, k);
    for (const KnowledgeKey& key : knowledge_keys()) {
      if (listed(needs.required, key.name) || listed(needs.optional, key.name)) continue;
      ScenarioKnowledge poisoned = k;
      poisoned.*key.field = std::numeric_limits<double>::quiet_NaN();
      EXPECT_EQ(tuned_params(name, poisoned), expected) << name << " reads " << key.name;
    }
  }
}

nlohmann::json scenario_with(const std::string& name, const nlohmann::json& params) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "rule_knowledge",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.5], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-4, "duration": 0.01}
  })");
  j["estimators"] = {{{"name", name}, {"params", params}}};
  return j;
}

TEST(RuleKnowledge, AModelFreeKalmanFilterNeedsNoFPlus) {
  const nlohmann::json params = {{"rule", "default"}, {"acceleration_bound", 80}};
  const Scenario s = parse_scenario(scenario_with("kalman", params), "inline");
  ScenarioKnowledge k;
  k.delta = 1e-4;
  k.acceleration_bound = 80;
  EXPECT_EQ(parse_case(s.grid[0].scenario, "inline").estimators[0].params, tuned_params("kalman", k));
}

TEST(RuleKnowledge, AMissingKeyNamesTheRuleTheKeyAndItsPath) {
  EXPECT_EQ(testing::scenario_error(scenario_with("kalman", {{"rule", "default"}, {"f_plus", 10}})),
            "inline: $.estimators[0].params.acceleration_bound: missing; the \"default\" rule of kalman needs it (it "
            "reads acceleration_bound; optional: noise_std)");
  EXPECT_EQ(testing::scenario_error(scenario_with("ekf", {{"rule", "default"}, {"acceleration_bound", 80}})),
            "inline: $.estimators[0].params.f_plus: missing; the \"default\" rule of ekf needs it (it reads f_plus; "
            "optional: noise_std, initial_position_spread, initial_velocity_spread)");
  EXPECT_EQ(testing::scenario_error(scenario_with("super_twisting", {{"rule", "condition5"}, {"q", 0.2}})),
            "inline: $.estimators[0].params.f_plus: missing; the \"condition5\" rule of super_twisting needs it (it "
            "reads f_plus; optional: q, lambda_safety)");
  // A misspelt key is still an error, not a default.
  EXPECT_NE(testing::scenario_error(
                scenario_with("levant", {{"rule", "default"}, {"acceleration_bound", 80}, {"f_pluss", 1}}))
                .find("did you mean \"f_plus\"?"),
            std::string::npos);
}

TEST(RuleKnowledge, ListNamesTheKeysOfEveryRule) {
  const testing::CommandResult r = testing::run_command(std::string(STOBENCH_BINARY) + " list");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (std::string_view name : estimator_names()) {
    const std::string line = "default/" + std::string(name);
    const std::size_t at = r.output.find(line);
    ASSERT_NE(at, std::string::npos) << r.output;
    const std::string rest = r.output.substr(at, r.output.find('\n', at) - at);
    EXPECT_NE(rest.find(describe_rule_knowledge(rule_knowledge(name))), std::string::npos) << rest;
  }
  EXPECT_NE(r.output.find("condition5"), std::string::npos);
}

}  // namespace
}  // namespace stobench
