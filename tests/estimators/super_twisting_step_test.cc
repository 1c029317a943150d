// The one-coordinate super-twisting steps against their defining equations, solved by hand.

#include "stobench/estimators/super_twisting_step.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace stobench {
namespace {

constexpr double kAlpha = 20.0, kLambda = 17.0, kDelta = 1e-2;

TEST(SuperTwistingStep, ExplicitIncrementIsEquationNine) {
  const double e = 0.04, z2 = -0.5, phi = 3.0;
  const SuperTwistingIncrement d = explicit_super_twisting_increment(e, z2, phi, kAlpha, kLambda, kDelta);
  EXPECT_DOUBLE_EQ(d.dz1, kDelta * (z2 + kLambda * 0.2));
  EXPECT_DOUBLE_EQ(d.dz2, kDelta * (phi + kAlpha));
  EXPECT_EQ(d.injection, kAlpha);
  // sign(0) = 0: no injection at zero error.
  const SuperTwistingIncrement zero = explicit_super_twisting_increment(0.0, z2, phi, kAlpha, kLambda, kDelta);
  EXPECT_EQ(zero.injection, 0.0);
  EXPECT_EQ(zero.dz1, kDelta * z2);
}

TEST(SuperTwistingStep, ImplicitSlidingCaseIsExact) {
  // b = y⁺ − z1 − δ z2 − δ² φ chosen inside the sliding set |b| <= α δ²: e⁺ = 0, s = b / (α δ²).
  const double z2 = 1.5, phi = -2.0, y_next = 0.3;
  for (double fraction : {-1.0, -0.5, 0.0, 0.25, 1.0}) {
    const double b = fraction * kAlpha * kDelta * kDelta;
    const double z1 = y_next - kDelta * z2 - kDelta * kDelta * phi - b;
    const SuperTwistingPoint p = implicit_super_twisting_step(z1, z2, y_next, phi, kAlpha, kLambda, kDelta);
    EXPECT_EQ(p.z1, y_next) << fraction;  // exactly the sample, not merely close
    // s = fraction up to the rounding of b (a few ulps of y_next ≈ 0.3, divided by α δ² = 2e-3).
    EXPECT_NEAR(p.injection, fraction * kAlpha, 1e-10) << fraction;
    EXPECT_NEAR(p.z2, z2 + kDelta * (phi + fraction * kAlpha), 1e-12) << fraction;
  }
}

TEST(SuperTwistingStep, ImplicitStepSolvesBackwardEulerOutsideSliding) {
  // Outside sliding, e⁺ ≠ 0 and s = sign(e⁺) = ±1; both implicit equations must hold at the
  // returned point to rounding (1e-14 on values of order 1).
  const double z1 = 0.1, z2 = -0.4, phi = 2.0;
  for (double y_next : {0.5, -0.3, 0.1 + 1e-5}) {
    const SuperTwistingPoint p = implicit_super_twisting_step(z1, z2, y_next, phi, kAlpha, kLambda, kDelta);
    const double e = y_next - p.z1;
    const double s = p.injection / kAlpha;
    ASSERT_NE(e, 0.0) << y_next;
    EXPECT_EQ(s, sign_of(e)) << y_next;
    EXPECT_NEAR(p.z1, z1 + kDelta * (p.z2 + kLambda * std::sqrt(std::abs(e)) * s), 1e-14) << y_next;
    EXPECT_NEAR(p.z2, z2 + kDelta * (phi + kAlpha * s), 1e-14) << y_next;
  }
}

TEST(SuperTwistingStep, ImplicitStepIsContinuousAtTheSlidingBoundary) {
  // Just outside |b| = α δ², |e⁺| = r² with r ≈ (|b| − α δ²) / (δ λ): e⁺ → 0 continuously.
  const double z2 = 0.0, phi = 0.0, y_next = 0.0;
  const double level = kAlpha * kDelta * kDelta;
  const double excess = 1e-9;
  const SuperTwistingPoint p =
      implicit_super_twisting_step(-(level + excess), z2, y_next, phi, kAlpha, kLambda, kDelta);
  const double r = excess / (kDelta * kLambda);
  EXPECT_NEAR(y_next - p.z1, r * r, 1e-3 * r * r);
  EXPECT_EQ(p.injection, kAlpha);
}

TEST(SuperTwistingStep, NamesRoundTripAndBadNamesAreRejected) {
  for (Discretization d : kAllDiscretizations) EXPECT_EQ(parse_discretization(discretization_name(d)), d);
  try {
    parse_discretization("runge_kutta");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("runge_kutta"), std::string::npos) << message;
    EXPECT_NE(message.find("semi_implicit"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace stobench
