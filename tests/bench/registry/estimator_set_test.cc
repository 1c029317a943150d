#include "bench/registry/estimator_set.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "stobench/estimators/tuning_rules.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"

namespace stobench {
namespace {

using Model = PlantNominalModel<Pendulum>;

Model model() { return Model(Pendulum::paper(), NominalTerms{}); }

/// What a rule may know of the paper's example (bench/experiments/paper_example.h has the
/// derivation): δ, no noise, f+ = 17, the bound on |θ̈|, x̂(0) = 0 against θ(0) = π/4.
ScenarioKnowledge paper_like_knowledge() {
  return {.delta = 1e-5,
          .noise_std = 0.0,
          .f_plus = 17.0,
          .acceleration_bound = 82.886,
          .initial_position_spread = 0.7853981633974483,
          .initial_velocity_spread = 1.0,
          .condition5_q = 0.1};
}

std::string error_of(const auto& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorSet, EveryNameIsBuiltFromItsTunedParameters) {
  const ScenarioKnowledge k = paper_like_knowledge();
  std::set<std::string> seen;
  for (std::string_view name : estimator_names()) {
    EXPECT_TRUE(seen.insert(std::string(name)).second) << name << " listed twice";
    const AnyEstimator<Model> e = make_estimator(name, tuned_params(name, k), model(), 1e-5, "x");
    EXPECT_EQ(estimator_name<Model>(e), name);
  }
  EXPECT_EQ(seen.size(), std::variant_size_v<AnyEstimator<Model>>);
}

TEST(EstimatorSet, ErrorsNameTheJsonPath) {
  const std::string wrong_size = error_of([] {
    make_estimator("luenberger", {{"omega_n", {1.0, 2.0}}, {"zeta", 1.0}}, model(), 1e-5, "scenario.estimators[3]");
  });
  EXPECT_NE(wrong_size.find("scenario.estimators[3].params.omega_n"), std::string::npos) << wrong_size;
  const std::string missing = error_of([] {
    make_estimator("high_gain", {{"a1", 2.0}, {"a2", 1.0}}, model(), 1e-5, "s.e[0]");
  });
  EXPECT_NE(missing.find("s.e[0].params.epsilon"), std::string::npos) << missing;
  const std::string typo = error_of([] {
    make_estimator("levant", {{"lipschitz_bound", 2.0}, {"lipshitz", 1.0}}, model(), 1e-5, "s.e[1]");
  });
  EXPECT_NE(typo.find("s.e[1].params.lipshitz"), std::string::npos) << typo;
  const std::string value = error_of([] {
    make_estimator("levant", {{"lipschitz_bound", -2.0}}, model(), 1e-5, "s.e[2]");
  });
  EXPECT_NE(value.find("s.e[2]"), std::string::npos) << value;
  EXPECT_NE(value.find("lipschitz_bound"), std::string::npos) << value;
  const std::string unknown = error_of([] { make_estimator("ukf", nlohmann::json::object(), model(), 1e-5, "s"); });
  EXPECT_NE(unknown.find("ukf"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("super_twisting"), std::string::npos) << unknown;  // lists the known names
}

TEST(EstimatorSet, TheSuperTwistingDiscretizationIsAParameter) {
  const nlohmann::json gains = {{"alpha", 20.0}, {"lambda", 17.0}};
  EXPECT_EQ(estimator_params<Model>(make_estimator("super_twisting", gains, model(), 1e-3, "x"))["discretization"],
            "explicit_euler");  // the paper's (9) when none is named
  for (Discretization d : kAllDiscretizations) {
    nlohmann::json p = gains;
    p["discretization"] = discretization_name(d);
    const AnyEstimator<Model> e = make_estimator("super_twisting", p, model(), 1e-3, "x");
    EXPECT_EQ(std::get<SuperTwistingObserver<Model>>(e).discretization(), d);
  }
  nlohmann::json typo = gains;
  typo["discretization"] = "implicid";
  const std::string message = error_of([&] { make_estimator("super_twisting", typo, model(), 1e-3, "s.e[4]"); });
  EXPECT_NE(message.find("s.e[4].params.discretization"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean \"implicit\""), std::string::npos) << message;
}

TEST(EstimatorSet, ParsesEstimatorLists) {
  EXPECT_EQ(parse_estimator_list("all").size(), estimator_names().size());
  EXPECT_EQ(parse_estimator_list("levant,luenberger"), (std::vector<std::string>{"levant", "luenberger"}));
  EXPECT_THROW(parse_estimator_list("levant,nope"), std::invalid_argument);
  EXPECT_THROW(parse_estimator_list("levant,levant"), std::invalid_argument);
  EXPECT_THROW(parse_estimator_list("levant,,ekf"), std::invalid_argument);
}

TEST(EstimatorSet, TypeErasureChangesNothing) {
  // Running through the variant gives bit for bit what the concrete type gives.
  const ScenarioKnowledge k = paper_like_knowledge();
  AnyEstimator<Model> erased = make_estimator("ekf_friction", tuned_params("ekf_friction", k), model(), 1e-4, "x");
  auto concrete = std::get<ExtendedKalmanFilter<Model, true>>(erased);
  std::vector<Sample<1>> samples;
  for (int i = 0; i < 300; ++i) samples.push_back({i * 1e-4, Vec<1>(std::sin(i * 1e-3)), Vec<1>(i % 3 - 1.0)});
  const std::vector<Estimate<1>> out = run_estimator(erased, std::span<const Sample<1>>(samples), Estimate<1>{});
  concrete.reset({});
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Estimate<1> x = concrete.step(samples[i]);
    ASSERT_EQ(out[i].q[0], x.q[0]);
    ASSERT_EQ(out[i].qdot[0], x.qdot[0]);
  }
}

}  // namespace
}  // namespace stobench
