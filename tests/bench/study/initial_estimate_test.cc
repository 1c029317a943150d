// "initial_estimate": "zero", "measured" or x̂(0) given per coordinate, on both ways a cell runs its
// estimators (the controller fed the true state, or fed the estimate).

#include <gtest/gtest.h>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/scenario.h"
#include "tests/bench/study/first_estimator_outcome.h"
#include "tests/bench/study/scenario_error.h"

namespace stobench {
namespace {

constexpr double kQ0 = 0.7853981633974483;  // the pendulum starts at π/4, at rest

/// The paper's pendulum, noise-free, one super-twisting observer started at initial_estimate.
nlohmann::json pendulum_with_start(const nlohmann::json& initial_estimate, const std::string& feedback) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "initial_estimate",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.7853981633974483], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-4, "duration": 0.2},
    "estimators": [{"name": "super_twisting", "params": {"alpha": 20, "lambda": 17}}]
  })");
  j["controller"]["feedback"] = feedback;
  j["estimators"][0]["initial_estimate"] = initial_estimate;
  return j;
}

TEST(InitialEstimate, GivenValuesAreWhereTheObserverStarts) {
  for (const std::string feedback : {"true_state", "estimate"}) {
    // From the true state x̂(0) = x(0) the error starts at 0 and, noise-free, stays at the
    // discretization's scale (the observer's model misses the pendulum's dry friction): far below
    // the 0.785 of the zero start.
    const EstimatorOutcome exact =
        testing::first_estimator_outcome(pendulum_with_start({{"q", {kQ0}}, {"qdot", {0.0}}}, feedback));
    EXPECT_LT(exact.position.peak, 1e-4) << feedback;
    const EstimatorOutcome zero = testing::first_estimator_outcome(pendulum_with_start("zero", feedback));
    EXPECT_NEAR(zero.position.peak, kQ0, 2e-3) << feedback;
    // x̂1(0) = q(0) + 0.25: the largest position error is the initial one, less at most one step's correction
    // δ λ √0.25 = 1e-4 · 17 · 0.5 = 8.5e-4, and never more.
    const EstimatorOutcome offset =
        testing::first_estimator_outcome(pendulum_with_start({{"q", {kQ0 + 0.25}}, {"qdot", {0.0}}}, feedback));
    EXPECT_LE(offset.position.peak, 0.25 + 1e-12) << feedback;
    EXPECT_GE(offset.position.peak, 0.25 - 8.5e-4 - 1e-12) << feedback;
    // x̂2(0) = 3 against q̇(0) = 0: the velocity error starts at 3 (the observer only pulls it down).
    const EstimatorOutcome fast =
        testing::first_estimator_outcome(pendulum_with_start({{"q", {kQ0}}, {"qdot", {3.0}}}, feedback));
    EXPECT_NEAR(fast.velocity.peak, 3.0, 0.05) << feedback;
  }
}

TEST(InitialEstimate, BadValuesAreRefusedWithTheirPath) {
  const auto message = testing::scenario_error;
  const std::string path = "$.estimators[0].initial_estimate";
  EXPECT_NE(message(pendulum_with_start({{"q", {0.1, 0.2}}, {"qdot", {0.0, 0.0}}}, "true_state"))
                .find(path + ": expected q and qdot of 1 coordinates"),
            std::string::npos);
  EXPECT_NE(message(pendulum_with_start({{"q", {0.1}}}, "true_state")).find(path + ".qdot: missing"),
            std::string::npos);
  EXPECT_NE(message(pendulum_with_start({{"q", {0.1}}, {"qdot", {0.0}}, {"qddot", {0.0}}}, "true_state"))
                .find(path + ".qddot: unknown key"),
            std::string::npos);
  EXPECT_NE(message(pendulum_with_start(0.5, "true_state")).find(path + ": expected \"zero\", \"measured\" or"),
            std::string::npos);
  EXPECT_NE(message(pendulum_with_start("measure", "true_state")).find("did you mean \"measured\"?"),
            std::string::npos);
}

}  // namespace
}  // namespace stobench
