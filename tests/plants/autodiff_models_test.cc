// The plant models and friction laws are templates on the scalar, so the EKF and Ceres can
// differentiate them: evaluated on ceres::Jet, their derivatives match the closed forms.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "stobench/plants/lugre_friction.h"
#include "stobench/plants/two_link_arm.h"

namespace stobench {
namespace {

using Jet2 = ceres::Jet<double, 2>;

TEST(Autodiff, LuGreBristleJacobianIsMinusItsStiffnessRate) {
  // ∂ż/∂z = −σ0 |v| / g(v) = −stiffness_rate(v), and ∂F/∂z = σ0 + σ1 ∂ż/∂z (1e-9 relative:
  // both sides are the same few operations, rounded differently).
  const LuGreFriction law;
  for (const double v : {-0.3, -0.002, 0.0005, 0.01, 1.0}) {
    const Jet2 vj(v, 0), zj(1e-6, 1);
    const Jet2 rate = law.state_rate(vj, zj);
    EXPECT_NEAR(rate.v[1], -law.stiffness_rate(v), 1e-9 * law.stiffness_rate(v)) << v;
    const Jet2 force = law.force(vj, zj);
    const double expected = law.bristle_stiffness - law.bristle_damping * law.stiffness_rate(v);
    EXPECT_NEAR(force.v[1], expected, 1e-9 * std::abs(expected)) << v;
  }
}

TEST(Autodiff, ArmInertiaAndGravityDerivativesMatchTheClosedForms) {
  // ∂M11/∂q2 = −2 m2 l1 lc2 sin q2, ∂M12/∂q2 = −m2 l1 lc2 sin q2, ∂G2/∂q1 = −m2 lc2 g sin(q1 + q2).
  const TwoLinkArm arm;
  const double q1 = 0.3, q2 = -0.8;
  const Vec<2, Jet2> q(Jet2(q1, 0), Jet2(q2, 1));
  const Mat<2, Jet2> m = arm.mass_matrix(q);
  const double a = arm.mass2 * arm.length1 * arm.center2;
  EXPECT_NEAR(m(0, 0).v[1], -2.0 * a * std::sin(q2), 1e-14);
  EXPECT_NEAR(m(0, 1).v[1], -a * std::sin(q2), 1e-14);
  EXPECT_EQ(m(0, 0).v[0], 0.0);
  const Vec<2, Jet2> g = arm.gravity_forces(q);
  EXPECT_NEAR(g[1].v[0], -arm.mass2 * arm.center2 * arm.gravity * std::sin(q1 + q2), 1e-14);
}

}  // namespace
}  // namespace stobench
