#include "stobench/estimators/gain_design.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace stobench {
namespace {

// Hand computations below are exact up to rounding: tolerance 1e-12 relative.
constexpr double kRelTol = 1e-12;

TEST(Condition5, PaperGainsAtHalfQMatchHandComputation) {
  // sqrt(2 / (20 - 17)) * (20 + 17) * (1 + 0.5) / (1 - 0.5) = sqrt(2/3) * 37 * 3
  const GainCheck c = check_condition5(20.0, 17.0, 17.0, 0.5);
  const double expected = std::sqrt(2.0 / 3.0) * 37.0 * 3.0;
  EXPECT_NEAR(c.lambda_min, expected, kRelTol * expected);
  EXPECT_TRUE(c.alpha_exceeds_f_plus);
  EXPECT_FALSE(c.satisfied);
  EXPECT_NEAR(c.margin, 17.0 / expected - 1.0, kRelTol);
}

TEST(Condition5, PaperGainsFailForEveryQ) {
  // The bound decreases to sqrt(2/3) * 37 = 30.21 as q -> 0, still above lambda = 17.
  EXPECT_NEAR(condition5_lambda_infimum(20.0, 17.0), std::sqrt(2.0 / 3.0) * 37.0, kRelTol * 31.0);
  for (double q : {1e-9, 0.01, 0.1, 0.5, 0.9}) EXPECT_FALSE(check_condition5(20.0, 17.0, 17.0, q).satisfied) << q;
}

TEST(Condition5, HandCaseJustAboveAndAtTheBound) {
  // alpha = 3, f+ = 1, q = 1/3: sqrt(2/2) * 4 * (4/3)/(2/3) = 8.
  EXPECT_NEAR(condition5_lambda_min(3.0, 1.0, 1.0 / 3.0), 8.0, 8.0 * kRelTol);
  const GainCheck above = check_condition5(3.0, 8.1, 1.0, 1.0 / 3.0);
  EXPECT_TRUE(above.satisfied);
  EXPECT_NEAR(above.margin, 8.1 / 8.0 - 1.0, 1e-12);
  EXPECT_FALSE(check_condition5(3.0, 7.9, 1.0, 1.0 / 3.0).satisfied);
}

TEST(Condition5, AlphaNotAboveFPlusAdmitsNoLambda) {
  const GainCheck c = check_condition5(1.0, 1000.0, 1.0, 0.5);
  EXPECT_FALSE(c.alpha_exceeds_f_plus);
  EXPECT_FALSE(c.satisfied);
  EXPECT_TRUE(std::isinf(c.lambda_min));
  EXPECT_TRUE(to_json(c)["lambda_min"].is_null());
}

TEST(Condition5, BadInputsThrowWithMessages) {
  EXPECT_THROW(check_condition5(-1.0, 1.0, 0.5, 0.5), std::invalid_argument);
  EXPECT_THROW(check_condition5(1.0, 0.0, 0.5, 0.5), std::invalid_argument);
  EXPECT_THROW(check_condition5(1.0, 1.0, -0.5, 0.5), std::invalid_argument);
  for (double q : {0.0, 1.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(check_condition5(2.0, 10.0, 1.0, q), std::invalid_argument) << q;
  }
  try {
    check_condition5(2.0, 10.0, 1.0, 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q must lie strictly between 0 and 1"), std::string::npos);
  }
}

TEST(GainDesign, DesignedGainsSatisfyCondition5) {
  for (double f_plus : {0.1, 1.0, 17.0, 250.0}) {
    for (double q : {0.05, 0.3, 0.8}) {
      const SuperTwistingGains g = design_gains_condition5(f_plus, q);
      const GainCheck c = check_condition5(g.alpha, g.lambda, f_plus, q);
      EXPECT_TRUE(c.satisfied) << f_plus << " " << q;
      EXPECT_NEAR(c.margin, 0.1, 1e-12);  // the default lambda_safety 1.1
    }
  }
}

TEST(GainDesign, AlphaThreeFPlusMinimisesTheLambdaBound) {
  const double f_plus = 5.0, q = 0.2;
  const SuperTwistingGains g = design_gains_condition5(f_plus, q);
  EXPECT_DOUBLE_EQ(g.alpha, 15.0);
  const double at_optimum = condition5_lambda_min(g.alpha, f_plus, q);
  EXPECT_NEAR(at_optimum, 4.0 * std::sqrt(f_plus) * 1.2 / 0.8, 1e-12 * at_optimum);
  for (double alpha : {5.5, 10.0, 14.0, 16.0, 30.0, 100.0})
    EXPECT_GT(condition5_lambda_min(alpha, f_plus, q), at_optimum);
}

TEST(GainDesign, RejectsBadInputs) {
  EXPECT_THROW(design_gains_condition5(0.0, 0.5), std::invalid_argument);
  EXPECT_THROW(design_gains_condition5(1.0, 0.5, 1.0), std::invalid_argument);
  EXPECT_THROW(design_gains_condition5(1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(levant_gains(-2.0), std::invalid_argument);
}

TEST(LevantRule, MatchesTheOneAndAHalfRootAndOnePointOneRule) {
  const SuperTwistingGains g = levant_gains(4.0);
  EXPECT_DOUBLE_EQ(g.lambda, 3.0);
  EXPECT_DOUBLE_EQ(g.alpha, 4.4);
}

}  // namespace
}  // namespace stobench
