// The plant models and friction laws are templates on the scalar, so the EKF and Ceres can
// differentiate them: evaluated on ceres::Jet (the fits) and on the EKF's dual numbers, their
// derivatives match the closed forms.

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

/// The partial derivatives of a nominal model of one coordinate with constant inertia M and no
/// Coriolis term, f = (u + d(t) − G(q) − viscous(q̇) − dry(q̇)) / M:
///   ∂f/∂q = −G'(q) / M,   ∂f/∂q̇ = −(viscous'(q̇) + dry'(q̇)) / M.
struct ClosedFormPartials {
  double d_position, d_velocity;
};

/// d/dv of the smoothed sign: tanh(v/w) gives (1 − tanh²(v/w)) / w, v / sqrt(v² + w²) gives
/// w² / (v² + w²)^(3/2).
double smoothed_sign_slope(const SignFunction& sign, double v) {
  const double w = sign.width;
  if (sign.kind == SignFunction::Kind::kTanh) return (1.0 - std::tanh(v / w) * std::tanh(v / w)) / w;
  return w * w / std::pow(v * v + w * w, 1.5);
}

/// A nominal model on the EKF's dual numbers (seeded with q and q̇) against the closed forms of
/// its partial derivatives, over a grid of states, inputs and times; its value against
/// acceleration() on doubles. 1e-14 relative: both sides are the same few operations a rounding or
/// two apart (the dual numbers multiply by a reciprocal where the doubles divide, ≤ 2 ulps
/// ≈ 4.4e-16 per division, terms up to ~30 rad/s²), while a sign error is off by 200 % and a
/// missing 1/M by a factor M (20 for the pendulum, 2 for the mass).
template <class Model, class Partials>
void expect_dual_numbers_give_the_closed_forms(const Model& model, Partials closed_form, const char* what) {
  using D = Dual<2>;
  for (const double q : {-2.5, -0.4, 0.0, 0.3, 1.7}) {
    for (const double v : {-3.0, -0.02, 0.0, 0.01, 2.0}) {
      for (const double u : {-1.5, 0.0, 0.8}) {
        for (const double t : {0.0, 1.3}) {
          const D dual = model.acceleration(t, Vec<1, D>(D(q, 0)), Vec<1, D>(D(v, 1)), Vec<1, D>(D(u)))[0];
          const auto at = [&] {
            return std::string(what) + " at q = " + std::to_string(q) + ", v = " + std::to_string(v) +
                   ", u = " + std::to_string(u) + ", t = " + std::to_string(t);
          };
          const double expected = model.acceleration(t, Vec<1>(q), Vec<1>(v), Vec<1>(u))[0];
          const ClosedFormPartials partials = closed_form(q, v);
          EXPECT_NEAR(dual.a, expected, 1e-14 * (1.0 + std::abs(expected))) << at();
          EXPECT_NEAR(dual.v[0], partials.d_position, 1e-14 * std::abs(partials.d_position)) << at();
          EXPECT_NEAR(dual.v[1], partials.d_velocity, 1e-14 * std::abs(partials.d_velocity)) << at();
        }
      }
    }
  }
}

TEST(Autodiff, NominalModelsOnDualNumbersGiveTheClosedFormPartialDerivatives) {
  const SignFunction tanh_sign = SignFunction::tanh(0.05), rational_sign = SignFunction::rational(0.02);
  const Pendulum p = Pendulum::paper();
  const double g = 0.5 * p.mass * p.gravity * p.length, vs = p.joint_friction.viscous, ps = p.joint_friction.coulomb;
  expect_dual_numbers_give_the_closed_forms(
      PlantNominalModel<Pendulum>(p, {}),
      [&](double q, double) {
        return ClosedFormPartials{-g * std::cos(q) / p.inertia, -vs / p.inertia};
      },
      "the paper's model");
  expect_dual_numbers_give_the_closed_forms(
      PlantNominalModel<Pendulum>(p, {.dry_friction = true, .dry_friction_sign = tanh_sign}),
      [&](double q, double v) {
        return ClosedFormPartials{-g * std::cos(q) / p.inertia,
                                  -(vs + ps * smoothed_sign_slope(tanh_sign, v)) / p.inertia};
      },
      "pendulum with a tanh Coulomb term");
  expect_dual_numbers_give_the_closed_forms(
      PlantNominalModel<Pendulum>(p, {.gravity = false, .dry_friction = true, .dry_friction_sign = rational_sign}),
      [&](double, double v) {
        return ClosedFormPartials{0.0, -(vs + ps * smoothed_sign_slope(rational_sign, v)) / p.inertia};
      },
      "pendulum without gravity, rational Coulomb term");
  const MassSpring mass_spring{.mass = 2.0, .stiffness = 4.0, .joint_friction = {.coulomb = 0.3, .viscous = 0.5}};
  expect_dual_numbers_give_the_closed_forms(
      PlantNominalModel<MassSpring>(mass_spring, {.dry_friction = true, .dry_friction_sign = tanh_sign}),
      [&](double, double v) {
        return ClosedFormPartials{-4.0 / 2.0, -(0.5 + 0.3 * smoothed_sign_slope(tanh_sign, v)) / 2.0};
      },
      "mass-spring");
  const StickSlipRig rig{.mass = 0.5, .stiffness = 3.0, .drive_velocity = 0.2, .drive_start = 0.1};
  expect_dual_numbers_give_the_closed_forms(
      PlantNominalModel<StickSlipRig>(rig, {.dry_friction = true, .dry_friction_sign = tanh_sign}),
      [&](double, double v) {
        return ClosedFormPartials{
            -3.0 / 0.5,
            -(rig.joint_friction.viscous + rig.joint_friction.coulomb * smoothed_sign_slope(tanh_sign, v)) / 0.5};
      },
      "stick-slip rig (driven)");
  const FrictionJoint<CoulombViscousFriction> joint{
      .inertia = 0.7, .gravity = 1.2, .offset = 0.3, .joint_friction = {.coulomb = 0.4, .viscous = 0.1}};
  expect_dual_numbers_give_the_closed_forms(
      PlantNominalModel<FrictionJoint<CoulombViscousFriction>>(joint, {.viscous_friction = false}),
      [&](double q, double) {
        return ClosedFormPartials{-1.2 * std::cos(q) / 0.7, 0.0};
      },
      "friction joint without its viscous term");
}

}  // namespace
}  // namespace stobench
