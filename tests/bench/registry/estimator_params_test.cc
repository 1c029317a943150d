#include "bench/registry/estimator_params.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "bench/registry/tuned_params.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"

namespace stobench {
namespace {

using PendulumModel = PlantNominalModel<Pendulum>;

PendulumModel paper_model() { return PendulumModel(Pendulum::paper(), NominalTerms{}); }

TEST(EstimatorParams, DescribeTheSuperTwistingGainsSchemeAndModel) {
  const SuperTwistingObserver<PendulumModel> sto(paper_model(), {Vec<1>(20.0), Vec<1>(17.0)}, 1e-5);
  const nlohmann::json p = estimator_params(sto);
  EXPECT_EQ(p["alpha"][0], 20.0);
  EXPECT_EQ(p["lambda"][0], 17.0);
  EXPECT_EQ(p["delta"], 1e-5);
  EXPECT_EQ(p["model"]["terms"]["dry_friction"], false);
  EXPECT_EQ(p["discretization"], "explicit_euler");
  const SuperTwistingObserver<PendulumModel> implicit(
      paper_model(), {Vec<1>(20.0), Vec<1>(17.0)}, 1e-5,
      {.discretization = Discretization::kImplicit, .injection_time_constant = 0.02});
  EXPECT_EQ(estimator_params(implicit)["discretization"], "implicit");
  EXPECT_EQ(estimator_params(implicit)["injection_time_constant"], 0.02);
}

TEST(EstimatorParams, ALevantDifferentiatorNamesItsRuleAndNoModel) {
  const LevantDifferentiator<1> d(Vec<1>(4.0), 1e-3);
  const nlohmann::json p = estimator_params(d);
  EXPECT_EQ(p["lipschitz_bound"][0], 4.0);
  EXPECT_DOUBLE_EQ(p["alpha"][0].get<double>(), 1.1 * 4.0);
  EXPECT_EQ(p["model"]["model"], "none");
}

/// A user's own model: acceleration() only, no describe().
struct UserModel {
  static constexpr int kDim = 1;
  template <typename T>
  Vec<1, T> acceleration(double, const Vec<1, T>& q, const Vec<1, T>&, const Vec<1, T>& u) const {
    return u - q;
  }
};

TEST(EstimatorParams, AModelWithoutADescriptionIsNamedAUserModel) {
  const SuperTwistingObserver<UserModel> sto(UserModel{}, {Vec<1>(2.0), Vec<1>(3.0)}, 1e-3);
  EXPECT_EQ(estimator_params(sto)["model"], "user_model");
}

TEST(TunedParams, EveryRuleByNameAndAnUnknownNameRefused) {
  const ScenarioKnowledge k{.delta = 1e-3, .noise_std = 0.1, .f_plus = 10.0, .acceleration_bound = 10.0};
  EXPECT_EQ(tuned_params("luenberger", k)["omega_n"], luenberger_rule(k).omega_n);
  EXPECT_EQ(tuned_params("kalman_ca", k)["noise_density"], kalman_rule(k, 3).noise_density);
  EXPECT_EQ(tuned_params("ekf_friction", k)["friction_sign_width"], ekf_rule(k, true).friction_sign_width);
  EXPECT_FALSE(tuned_params("ekf", k).contains("friction_sign_width"));
  EXPECT_EQ(tuned_params("super_twisting", k)["alpha"], 30.0);  // α = 3 f+
  EXPECT_THROW(tuned_params("nope", k), std::invalid_argument);
}

TEST(JsonDescription, AnUnboundedLambdaMinIsWrittenAsNullWithItsReason) {
  const nlohmann::json j = to_json(check_condition5(1.0, 1000.0, 1.0, 0.5));
  EXPECT_TRUE(j["lambda_min"].is_null());
  EXPECT_TRUE(j.contains("lambda_min_note"));
  EXPECT_FALSE(j["satisfied"]);
}

}  // namespace
}  // namespace stobench
