// The scenario's "disturbance": sums of terms, per joint, entering as a force/torque or as an
// acceleration; the first form {"bias", "amplitude", "frequency"} reads as before.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bench/study/case_spec.h"
#include "bench/study/cell_files.h"
#include "bench/study/cell_runner.h"
#include "bench/study/scenario.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/two_link_arm.h"
#include "tests/bench/study/scenario_error.h"

namespace stobench {
namespace {

nlohmann::json pendulum_study(const nlohmann::json& disturbance) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "disturbance",
    "plant": {"type": "pendulum", "inertia": 0.5},
    "initial_state": {"q": [0.5], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-4, "duration": 0.2},
    "estimators": [{"name": "super_twisting", "params": {"alpha": 20, "lambda": 17}}]
  })");
  j["disturbance"] = disturbance;
  return j;
}

CaseSpec case_of(const nlohmann::json& scenario) {
  return parse_case(parse_scenario(scenario, "inline").grid[0].scenario, "inline");
}

std::string metrics_of(const CaseSpec& c) {
  nlohmann::json j = to_json(run_cell(c, 0, 0, 1));
  for (nlohmann::json& e : j["estimators"]) e.erase("ns_per_step");
  return j.dump();
}

nlohmann::json sinusoid(double a, double omega, double phase) {
  return {{"kind", "sinusoid"}, {"amplitude", a}, {"frequency", omega}, {"phase", phase}};
}

TEST(Disturbance, ASumOfSinusoidsIsItsClosedForm) {
  // The published 0.5 sin 2t + 0.5 cos 2t = (√2 / 2) sin(2t + π/4).
  const CaseSpec c =
      case_of(pendulum_study({{"terms", {sinusoid(0.5, 2.0, 0.0), sinusoid(0.5, 2.0, std::numbers::pi / 2)}}}));
  const Pendulum plant{.inertia = 0.5};
  for (double t : {0.0, 0.3, 1.1, 2.7}) {
    EXPECT_NEAR(c.sampling.disturbance.force(plant, t, Vec<1>(0.5))[0],
                std::sqrt(0.5) * std::sin(2 * t + std::numbers::pi / 4), 1e-15);
  }
}

TEST(Disturbance, TheFirstFormIsABiasAndASinusoidAsAForce) {
  const nlohmann::json first = {{"bias", 0.1}, {"amplitude", 0.2}, {"frequency", 3.0}};
  const CaseSpec c = case_of(pendulum_study(first));
  const Pendulum plant{.inertia = 0.5};
  for (double t : {0.0, 0.4, 1.3}) {
    EXPECT_NEAR(c.sampling.disturbance.force(plant, t, Vec<1>(0.5))[0], 0.1 + 0.2 * std::sin(3 * t), 1e-15);
  }
  // The same terms in the new form run the same cell, and as an acceleration Δ / J on the pendulum
  // of J = 0.5 too (halving is exact in binary, so the cells agree to the bit).
  const nlohmann::json terms = {{{"kind", "constant"}, {"value", 0.1}}, sinusoid(0.2, 3.0, 0.0)};
  const nlohmann::json halved = {{{"kind", "constant"}, {"value", 0.2}}, sinusoid(0.4, 3.0, 0.0)};
  const std::string reference = metrics_of(c);
  EXPECT_EQ(metrics_of(case_of(pendulum_study({{"enters_as", "force"}, {"terms", terms}}))), reference);
  EXPECT_EQ(metrics_of(case_of(pendulum_study({{"enters_as", "acceleration"}, {"terms", halved}}))), reference);
  EXPECT_NE(metrics_of(case_of(pendulum_study({{"enters_as", "acceleration"}, {"terms", terms}}))), reference);
}

TEST(Disturbance, EachJointHasItsOwnTermsAndAnAccelerationIsScaledByTheMassMatrix) {
  nlohmann::json j = pendulum_study(
      {{{"enters_as", "acceleration"}, {"terms", {{{"kind", "constant"}, {"value", 1.0}}}}},
       {{"terms",
         {{{"kind", "step"}, {"height", 2.0}, {"time", 0.1}}, {{"kind", "ramp"}, {"slope", 3.0}, {"time", 0.2}}}}}});
  j["plant"] = {{"type", "two_link_arm"}};
  j["controller"] = {{"type", "tracking"}};
  j["initial_state"] = {{"q", {0.1, 0.2}}, {"qdot", {0.0, 0.0}}};
  const CaseSpec c = case_of(j);
  const TwoLinkArm arm{};
  const Vec<2> q(0.3, -0.4);
  const Mat<2> m = mass_matrix(arm, q);
  for (double t : {0.05, 0.15, 0.5}) {
    const Vec<2> f = c.sampling.disturbance.force(arm, t, q);
    // Joint 0 accelerated by 1: M(q) [1, 0]ᵀ; joint 1 pushed by 2 [t ≥ 0.1] + 3 (t − 0.2) [t ≥ 0.2].
    EXPECT_NEAR(f[0], m(0, 0), 1e-15) << t;
    EXPECT_NEAR(f[1], m(1, 0) + (t >= 0.1 ? 2.0 : 0.0) + (t >= 0.2 ? 3.0 * (t - 0.2) : 0.0), 1e-15) << t;
  }
  EXPECT_TRUE(std::isfinite(run_cell(c, 0, 0, 1).estimators.at(0).velocity.peak));
}

TEST(Disturbance, BadFormsAreRefusedWithTheirPath) {
  auto message = [](const nlohmann::json& disturbance) { return testing::scenario_error(pendulum_study(disturbance)); };
  const nlohmann::json constant = {{"terms", {{{"kind", "constant"}, {"value", 1.0}}}}};
  EXPECT_NE(
      message({constant, constant}).find("$.disturbance: expected one disturbance for every joint or an array of 1"),
      std::string::npos);
  EXPECT_NE(message({{"terms", {{{"kind", "sine"}}}}}).find("$.disturbance.terms[0].kind: unknown value \"sine\""),
            std::string::npos);
  EXPECT_NE(message({{"terms", {{{"kind", "sinusoid"}, {"amplitude", 1}, {"frequency", 2}, {"phse", 1}}}}})
                .find("$.disturbance.terms[0].phse: unknown key \"phse\" (did you mean \"phase\"?)"),
            std::string::npos);
  EXPECT_NE(message({{"terms", {{{"kind", "step"}, {"height", 1.0}}}}}).find("$.disturbance.terms[0].time: missing"),
            std::string::npos);
  EXPECT_NE(message({{"enters_as", "torque"}, {"terms", nlohmann::json::array()}})
                .find("$.disturbance.enters_as: unknown value \"torque\""),
            std::string::npos);
  EXPECT_NE(message({{"terms", 1}}).find("$.disturbance.terms: expected an array of terms"), std::string::npos);
  EXPECT_NE(message(nlohmann::json::array()).find("$.disturbance: expected one disturbance per joint"),
            std::string::npos);
}

}  // namespace
}  // namespace stobench
