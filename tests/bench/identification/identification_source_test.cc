// An identification file as the source of a scenario's gains and nominal model
// (bench/identification/identification_source.h): what goes where, and every malformed or mismatched file
// rejected with its name and JSON path.

#include "bench/identification/identification_source.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "bench/io/json_reader.h"
#include "bench/registry/plant_registry.h"
#include "bench/study/case_spec.h"
#include "bench/study/scenario.h"

namespace stobench {
namespace {

/// The paper's pendulum with a super-twisting observer, Levant's differentiator and a Kalman
/// filter, under the twisting controller.
nlohmann::json pendulum_scenario() {
  return nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1",
    "name": "identified",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.5], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-4, "duration": 0.5},
    "estimators": [
      {"name": "super_twisting", "label": "sto", "params": {"alpha": 1, "lambda": 1}},
      {"name": "levant", "params": {"lipschitz_bound": 1}},
      {"name": "kalman", "params": {"noise_density": 1, "measurement_variance": 1e-8}}
    ]
  })");
}

/// A file as `stobench identify` writes it, reduced to what run reads (plus a key it ignores).
/// The values are made up; the tests check where they go.
nlohmann::json identification(int joints = 1) {
  const nlohmann::json joint = nlohmann::json::parse(R"({
    "joint": 0,
    "parameters": {"coulomb": {"value": 0.3, "standard_error": 0.01, "fitted": true},
                   "viscous": {"value": 0.25, "standard_error": 0.01, "fitted": true},
                   "inertia": {"value": 0.06, "standard_error": 0.001, "fitted": true}},
    "f_plus": {"value": 6.0, "velocity_range": 2.0, "acceleration_bound": 40.0},
    "gains": [{"rule": "condition5", "alpha": 18.0, "lambda": 20.0,
               "condition5": {"margin": 0.1, "satisfied": true}},
              {"rule": "levant", "alpha": 6.6, "lambda": 3.7,
               "condition5": {"margin": -0.9, "satisfied": false}}]
  })");
  nlohmann::json doc = {
      {"schema", kIdentificationSchema},
      {"kind", "friction_identification"},
      {"results",
       {{"options", {{"nominal_viscous", true}, {"k_sigma", 3.0}, {"q", 0.5}}}, {"joints", nlohmann::json::array()}}}};
  for (int j = 0; j < joints; ++j) doc["results"]["joints"].push_back(joint);
  return doc;
}

/// --identification id.json[=label[:rule]].
IdentificationUse use_of(const std::string& label, const std::string& rule = "") { return {"id.json", label, rule}; }

std::string message_of(const nlohmann::json& scenario, const nlohmann::json& id, const IdentificationUse& use) {
  try {
    apply_identification(scenario, "s.json", id, use);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(IdentificationSource, PutsTheConditionFiveGainsAndTheIdentifiedModelInTheLabelledObserver) {
  const nlohmann::json applied =
      apply_identification(pendulum_scenario(), "s.json", identification(), use_of("sto", ""));
  const nlohmann::json& sto = applied["estimators"][0];
  EXPECT_EQ(sto["params"], (nlohmann::json{{"alpha", 18.0}, {"lambda", 20.0}}));
  // The model f+ was computed for: J and σ2 q̇ known, no dry friction.
  EXPECT_EQ(sto["model"]["viscous_friction"], true);
  EXPECT_EQ(sto["model"]["dry_friction"], false);
  EXPECT_EQ(sto["model"]["mismatch"]["inertia"], 0.06);
  EXPECT_EQ(sto["model"]["mismatch"]["friction"]["coulomb"], 0.3);
  EXPECT_EQ(sto["model"]["mismatch"]["friction"]["viscous"], 0.25);
  // Only the labelled estimator changes.
  EXPECT_EQ(applied["estimators"][1], pendulum_scenario()["estimators"][1]);
  // The record names the file, the rule and the margin of (5).
  ASSERT_EQ(applied["identification"].size(), 1u);
  EXPECT_EQ(applied["identification"][0]["file"], "id.json");
  EXPECT_EQ(applied["identification"][0]["rule"], "condition5");
  EXPECT_EQ(applied["identification"][0]["condition5_margin"], 0.1);
  EXPECT_EQ(applied["identification"][0]["f_plus"], 6.0);

  // The scenario stays valid, and the observer's model is the identified one:
  //   f(t, q, q̇, u) = (u − σ2 q̇ − (M g L / 2) sin q) / J_identified
  // with the pendulum's own gravity term (the paper's values).
  const CaseSpec c = parse_case(parse_scenario(applied, "s.json").grid.front().scenario, "s.json: $");
  visit_plant(c.plant, c.plant_path, [&](const auto& plant) {
    using Plant = std::decay_t<decltype(plant)>;
    if constexpr (std::is_same_v<Plant, Pendulum>) {
      const auto model = model_of(plant, c.estimators[0]);
      const double q = 0.4, qdot = -0.7, u = 1.3;
      const double expected = (u - 0.25 * qdot - 0.5 * plant.mass * plant.gravity * plant.length * std::sin(q)) / 0.06;
      // Rounding of a few operations on O(10) numbers.
      constexpr double kTolerance = 1e-12;
      EXPECT_NEAR(model.acceleration(0.0, Vec<1>(q), Vec<1>(qdot), Vec<1>(u))[0], expected, kTolerance);
    } else {
      ADD_FAILURE() << "the scenario's plant is the pendulum";
    }
  });
}

TEST(IdentificationSource, LevantRuleAndTheDifferentiatorsBound) {
  const nlohmann::json levant_rule =
      apply_identification(pendulum_scenario(), "s.json", identification(), use_of("sto", "levant"));
  EXPECT_EQ(levant_rule["estimators"][0]["params"], (nlohmann::json{{"alpha", 6.6}, {"lambda", 3.7}}));
  EXPECT_EQ(levant_rule["identification"][0]["condition5_satisfied"], false);

  // No label: every super_twisting (condition 5) and levant estimator; the differentiator gets
  // the log's largest |q̈| and no model (it has none).
  const nlohmann::json all = apply_identification(pendulum_scenario(), "s.json", identification(), use_of(""));
  EXPECT_EQ(all["estimators"][0]["params"]["alpha"], 18.0);
  EXPECT_EQ(all["estimators"][1]["params"], (nlohmann::json{{"lipschitz_bound", 40.0}}));
  EXPECT_FALSE(all["estimators"][1].contains("model"));
  EXPECT_EQ(all["estimators"][2], pendulum_scenario()["estimators"][2]);
  EXPECT_EQ(all["identification"].size(), 2u);
  parse_scenario(all, "s.json");  // valid
}

TEST(IdentificationSource, NJointFilesGiveArraysAndKnownInertiaIsNotReplaced) {
  nlohmann::json arm = pendulum_scenario();
  arm["plant"] = {{"type", "two_link_arm"}};
  arm["initial_state"] = {{"q", {0.1, 0.2}}, {"qdot", {0.0, 0.0}}};
  const nlohmann::json applied = apply_identification(arm, "s.json", identification(2), use_of("sto"));
  EXPECT_EQ(applied["estimators"][0]["params"]["alpha"], (nlohmann::json{18.0, 18.0}));
  EXPECT_EQ(applied["estimators"][0]["model"]["mismatch"]["friction"].size(), 2u);
  // The arm's M(q) is not one number: its inertia stays the plant's.
  EXPECT_FALSE(applied["estimators"][0]["model"]["mismatch"].contains("inertia"));
  parse_scenario(applied, "s.json");

  nlohmann::json known = identification();
  known["results"]["joints"][0]["parameters"]["inertia"]["fitted"] = false;
  const nlohmann::json held = apply_identification(pendulum_scenario(), "s.json", known, use_of("sto"));
  EXPECT_FALSE(held["estimators"][0]["model"]["mismatch"].contains("inertia"));
}

TEST(IdentificationSource, MalformedOrMismatchedFilesNameTheFileAndThePath) {
  const IdentificationUse use = use_of("sto");
  struct Case {
    const char* what;
    nlohmann::json id;
    const char* expected;  ///< a fragment of the message
  };
  nlohmann::json bad_schema = identification();
  bad_schema["schema"] = "stobench/tuned-gains/v1";
  nlohmann::json no_coulomb = identification();
  no_coulomb["results"]["joints"][0]["parameters"].erase("coulomb");
  nlohmann::json negative_viscous = identification();
  negative_viscous["results"]["joints"][0]["parameters"]["viscous"]["value"] = -0.1;
  nlohmann::json no_gains = identification();
  no_gains["results"]["joints"][0]["gains"] = nlohmann::json::array();
  nlohmann::json unknown_rule = identification();
  unknown_rule["results"]["joints"][0]["gains"][0]["rule"] = "guess";
  nlohmann::json bad_f_plus = identification();
  bad_f_plus["results"]["joints"][0]["f_plus"]["value"] = "large";
  const Case cases[] = {
      {"wrong schema", bad_schema, "id.json: $.schema: expected \"stobench/identification/v1\""},
      {"two joints for the pendulum", identification(2),
       "id.json: $.results.joints: 2 joint(s) identified, but the plant of s.json has 1"},
      {"no Coulomb level", no_coulomb, "id.json: $.results.joints[0].parameters.coulomb"},
      {"negative viscous", negative_viscous,
       "id.json: $.results.joints[0].parameters.viscous.value: expected a number >= 0"},
      {"no gains", no_gains, "id.json: $.results.joints[0].gains: has no \"condition5\" recommendation"},
      {"unknown rule", unknown_rule, "id.json: $.results.joints[0].gains[0].rule"},
      {"f+ not a number", bad_f_plus, "id.json: $.results.joints[0].f_plus.value"},
      {"not an object", nlohmann::json::array(), "id.json: $"},
  };
  for (const Case& c : cases) {
    EXPECT_NE(message_of(pendulum_scenario(), c.id, use).find(c.expected), std::string::npos)
        << c.what << ": " << message_of(pendulum_scenario(), c.id, use);
  }
  // Scenario side: an unknown label (with a near miss), an estimator the file cannot tune, a
  // mismatch that would scale the identified model.
  EXPECT_NE(message_of(pendulum_scenario(), identification(), use_of("stoo"))
                .find("s.json: $.estimators: has no estimator labelled \"stoo\" (did you mean \"sto\"?)"),
            std::string::npos);
  EXPECT_NE(message_of(pendulum_scenario(), identification(), use_of("kalman"))
                .find("s.json: $.estimators[2].name: \"kalman\""),
            std::string::npos);
  EXPECT_NE(message_of(pendulum_scenario(), identification(), use_of("levant", "levant"))
                .find("not of levant with rule levant"),
            std::string::npos);
  nlohmann::json scaled = pendulum_scenario();
  scaled["estimators"][0]["model"] = {{"mismatch", {{"parameter_fraction", 0.1}}}};
  EXPECT_NE(message_of(scaled, identification(), use).find("s.json: $.estimators[0].model.mismatch.parameter_fraction"),
            std::string::npos);
}

TEST(IdentificationSource, ParsesFileLabelAndRule) {
  IdentificationUse u = parse_identification_use("dir/id.json");
  EXPECT_EQ(u.file, "dir/id.json");
  EXPECT_TRUE(u.label.empty());
  u = parse_identification_use("a=b.json=sto:x:levant");
  EXPECT_EQ(u.file, "a=b.json");
  EXPECT_EQ(u.label, "sto:x");
  EXPECT_EQ(u.rule, "levant");
  EXPECT_THROW(parse_identification_use("id.json=sto:guess"), std::invalid_argument);
  EXPECT_THROW(parse_identification_use("id.json="), std::invalid_argument);
  EXPECT_THROW(parse_identification_use("=sto"), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
