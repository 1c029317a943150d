// model.mismatch.parameters: the observer's nominal model built from named physical parameters of
// any plant (as the plant itself names them), and an unknown name refused with the known ones.

#include <gtest/gtest.h>

#include <set>

#include "bench/registry/plant_registry.h"
#include "bench/study/case_spec.h"
#include "bench/study/scenario.h"
#include "tests/bench/study/scenario_error.h"

namespace stobench {
namespace {

nlohmann::json arm_with_model(const nlohmann::json& parameters) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "arm_mismatch",
    "plant": {"type": "two_link_arm", "mass1": 1.1, "mass2": 1.1, "length1": 0.9, "length2": 0.9},
    "initial_state": {"q": [0.1, 0.2], "qdot": [0, 0]},
    "controller": {"type": "none"},
    "sampling": {"delta": 1e-3, "duration": 0.01},
    "estimators": [{"name": "super_twisting", "params": {"alpha": 20, "lambda": 17}}]
  })");
  j["estimators"][0]["model"] = {{"mismatch", {{"parameters", parameters}}}};
  return j;
}

TEST(ModelParameters, TheArmsNominalModelIsTheArmOfTheNominalMassesAndLengths) {
  // True M = 1.1, L = 0.9 on both links; the observer's model M = 1, L = 1 must be, bit for bit, the
  // model of the arm built with M = 1, L = 1 (and nothing else changed).
  const nlohmann::json nominal = {{"mass1", 1.0}, {"mass2", 1.0}, {"length1", 1.0}, {"length2", 1.0}};
  const CaseSpec c = parse_case(parse_scenario(arm_with_model(nominal), "inline").grid[0].scenario, "inline");
  TwoLinkArm truth, reference;  // the scenario's arm: the defaults but its masses and lengths
  truth.mass1 = truth.mass2 = 1.1;
  truth.length1 = truth.length2 = 0.9;
  reference.mass1 = reference.mass2 = reference.length1 = reference.length2 = 1.0;
  const auto model = model_of(truth, c.estimators[0]);
  const auto expected = estimator_model(reference, NominalTerms{}, ModelMismatch{}, ModelOverrides{});
  const auto unmatched = estimator_model(truth, NominalTerms{}, ModelMismatch{}, ModelOverrides{});
  for (const Vec<2>& q : {Vec<2>(0.1, 0.2), Vec<2>(-1.0, 2.0)}) {
    const Vec<2> qdot(0.5, -0.3), u(1.0, -2.0);
    EXPECT_EQ(model.acceleration(0.0, q, qdot, u), expected.acceleration(0.0, q, qdot, u));
    EXPECT_NE(model.acceleration(0.0, q, qdot, u), unmatched.acceleration(0.0, q, qdot, u));
  }
}

TEST(ModelParameters, AnUnknownNameIsRefusedWithTheKnownOnes) {
  EXPECT_EQ(testing::scenario_error(arm_with_model({{"M", 1.0}})),
            "inline: $.estimators[0].model.mismatch.parameters.M: unknown parameter \"M\" of the two_link_arm plant; "
            "its parameters: mass1, mass2, length1, length2, center1, center2, inertia1, inertia2, gravity");
  EXPECT_EQ(testing::scenario_error(arm_with_model({{"lenght1", 1.0}})).find("(did you mean \"length1\"?)") !=
                std::string::npos,
            true);
  EXPECT_EQ(
      testing::scenario_error(arm_with_model({{"mass1", -1.0}})),
      "inline: $.estimators[0].model.mismatch.parameters: two_link_arm.mass1 must be a finite number > 0, got -1");
  // A signal has no physical parameter (its model is zero).
  nlohmann::json signal = arm_with_model({{"mass", 2.0}});
  signal["plant"] = {{"type", "signal"}, {"terms", {{{"kind", "sinusoid"}, {"amplitude", 1}, {"frequency", 1}}}}};
  signal["initial_state"] = {{"q", {0}}, {"qdot", {1}}};
  EXPECT_EQ(testing::scenario_error(signal),
            "inline: $.estimators[0].model.mismatch.parameters.mass: unknown parameter \"mass\" of the signal plant; "
            "its parameters: none");
}

/// The numeric keys of a plant's describe(): its physical parameters as it names them.
template <class Plant>
std::set<std::string> described_numbers(const Plant& p) {
  std::set<std::string> keys;
  const nlohmann::json description = p.describe();
  for (const auto& [key, value] : description.items())
    if (value.is_number()) keys.insert(key);
  return keys;
}

template <class Plant>
std::set<std::string> named(Plant p) {
  std::set<std::string> names;
  for (const auto& [name, field] : named_parameters(p)) names.insert(name);
  return names;
}

TEST(ModelParameters, EveryModelPlantNamesEveryParameterItDescribes) {
  EXPECT_EQ(named(Pendulum::paper()), described_numbers(Pendulum::paper()));
  EXPECT_EQ(named(MassSpring{}), described_numbers(MassSpring{}));
  EXPECT_EQ(named(StickSlipRig{}), described_numbers(StickSlipRig{}));
  EXPECT_EQ(named(TwoLinkArm{}), described_numbers(TwoLinkArm{}));
}

}  // namespace
}  // namespace stobench
