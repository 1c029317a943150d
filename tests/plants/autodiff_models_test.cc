// The plant models and friction laws are templates on the scalar, so the EKF and Ceres can
// differentiate them: evaluated on ceres::Jet, their derivatives match the closed forms; the
// nominal models' analytic Jacobians match the dual numbers the EKF otherwise differentiates with.

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "stobench/estimators/dual_number.h"
#include "stobench/plants/friction_joint.h"
#include "stobench/plants/lugre_friction.h"
#include "stobench/plants/mass_spring.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/stick_slip_rig.h"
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

/// A nominal model's acceleration_jacobian() against its acceleration() on dual numbers (the
/// EKF's fallback and check), over a grid of states, inputs and times: f against acceleration()
/// on doubles and the partial derivatives against the dual numbers' to 1e-14 relative (of
/// 1 + |f| for f, whose terms may cancel): the two sides are the same operations a rounding or two
/// apart (the dual numbers multiply by a reciprocal where the doubles divide, ≤ 2 ulps ≈ 4.4e-16
/// per division, terms up to ~30 rad/s²), while a sign error is off by 200 % and a missing 1/M by
/// a factor M (20 for the pendulum, 2 for the mass).
template <class Model>
void expect_jacobian_matches_dual_numbers(const Model& model, const char* what) {
  static_assert(AnalyticJacobianModel<Model>);
  using D = Dual<2>;
  for (const double q : {-2.5, -0.4, 0.0, 0.3, 1.7}) {
    for (const double v : {-3.0, -0.02, 0.0, 0.01, 2.0}) {
      for (const double u : {-1.5, 0.0, 0.8}) {
        for (const double t : {0.0, 1.3}) {
          const AccelerationJacobian<1> f = model.acceleration_jacobian(t, Vec<1>(q), Vec<1>(v), Vec<1>(u));
          const D dual = model.acceleration(t, Vec<1, D>(D(q, 0)), Vec<1, D>(D(v, 1)), Vec<1, D>(D(u)))[0];
          const auto at = [&] {
            return std::string(what) + " at q = " + std::to_string(q) + ", v = " + std::to_string(v) +
                   ", u = " + std::to_string(u) + ", t = " + std::to_string(t);
          };
          const double expected = model.acceleration(t, Vec<1>(q), Vec<1>(v), Vec<1>(u))[0];
          EXPECT_NEAR(f.acceleration[0], expected, 1e-14 * (1.0 + std::abs(expected))) << at();
          EXPECT_NEAR(f.d_position[0], dual.v[0], 1e-14 * std::abs(dual.v[0])) << at();
          EXPECT_NEAR(f.d_velocity[0], dual.v[1], 1e-14 * std::abs(dual.v[1])) << at();
        }
      }
    }
  }
}

TEST(Autodiff, NominalModelJacobiansMatchTheDualNumbers) {
  const SignFunction tanh_sign = SignFunction::tanh(0.05), rational_sign = SignFunction::rational(0.02);
  const Pendulum pendulum = Pendulum::paper();
  expect_jacobian_matches_dual_numbers(PlantNominalModel<Pendulum>(pendulum, {}), "the paper's model");
  expect_jacobian_matches_dual_numbers(
      PlantNominalModel<Pendulum>(pendulum, {.dry_friction = true, .dry_friction_sign = tanh_sign}),
      "pendulum with a tanh Coulomb term");
  expect_jacobian_matches_dual_numbers(
      PlantNominalModel<Pendulum>(pendulum,
                                  {.gravity = false, .dry_friction = true, .dry_friction_sign = rational_sign}),
      "pendulum without gravity, rational Coulomb term");
  const MassSpring mass_spring{.mass = 2.0, .stiffness = 4.0, .joint_friction = {.coulomb = 0.3, .viscous = 0.5}};
  expect_jacobian_matches_dual_numbers(
      PlantNominalModel<MassSpring>(mass_spring, {.dry_friction = true, .dry_friction_sign = tanh_sign}),
      "mass-spring");
  const StickSlipRig rig{.mass = 0.5, .stiffness = 3.0, .drive_velocity = 0.2, .drive_start = 0.1};
  expect_jacobian_matches_dual_numbers(
      PlantNominalModel<StickSlipRig>(rig, {.dry_friction = true, .dry_friction_sign = tanh_sign}),
      "stick-slip rig (driven)");
  const FrictionJoint<CoulombViscousFriction> joint{
      .inertia = 0.7, .gravity = 1.2, .offset = 0.3, .joint_friction = {.coulomb = 0.4, .viscous = 0.1}};
  expect_jacobian_matches_dual_numbers(
      PlantNominalModel<FrictionJoint<CoulombViscousFriction>>(joint, {.viscous_friction = false}),
      "friction joint without its viscous term");
}

}  // namespace
}  // namespace stobench
