#include "stobench/plants/two_link_arm.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "stobench/estimators/super_twisting_observer.h"
#include "stobench/plants/computed_torque_controller.h"
#include "stobench/plants/mechanical_plant.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/random.h"
#include "stobench/plants/sampled_run.h"
#include "stobench/plants/truth_simulator.h"

namespace stobench {
namespace {

TwoLinkArm frictionless_arm() {
  TwoLinkArm arm;
  arm.joint_friction = {CoulombViscousFriction{}, CoulombViscousFriction{}};
  return arm;
}

double energy(const TwoLinkArm& arm, const Vec<2>& q, const Vec<2>& qdot) {
  return 0.5 * qdot.dot(arm.mass_matrix(q) * qdot) + arm.potential_energy(q);
}

TEST(TwoLinkArm, ModelOneReachesItsOwnMassMatrixCoriolisAndPerJointFriction) {
  // The arm is not a SingleJointPlant: the free functions of mechanical_plant.h are its members,
  // and joint j's law is element j of its array.
  static_assert(MechanicalPlant<TwoLinkArm> && !SingleJointPlant<TwoLinkArm>);
  const TwoLinkArm arm;
  const Vec<2> q(0.3, -1.1), qdot(0.7, 0.2);
  EXPECT_EQ(mass_matrix(arm, q), arm.mass_matrix(q));
  EXPECT_EQ(coriolis_forces(arm, q, qdot), arm.coriolis_forces(q, qdot));
  EXPECT_EQ(&friction_of(arm, 0), &arm.joint_friction[0]);
  EXPECT_EQ(&friction_of(arm, 1), &arm.joint_friction[1]);
}

TEST(TwoLinkArm, MassMatrixIsSymmetricPositiveDefiniteAtRandomConfigurations) {
  // Symmetric to the last bit (both off-diagonal entries are one expression). M depends on q2
  // only; a scan of q2 over [0, 2π) in closed form gives λ_min(M) >= 0.066 for the default
  // parameters, so λ_min > 0.06 is the check (a sign error in the cos q2 terms breaks it).
  const TwoLinkArm arm;
  Rng rng(5);
  for (int i = 0; i < 1000; ++i) {
    const Vec<2> q(10.0 * (rng.uniform01() - 0.5), 10.0 * (rng.uniform01() - 0.5));
    const Mat<2> m = arm.mass_matrix(q);
    EXPECT_EQ(m(0, 1), m(1, 0));
    const Eigen::SelfAdjointEigenSolver<Mat<2>> eig(m);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.06) << q.transpose();
  }
}

TEST(TwoLinkArm, MdotMinusTwoCIsSkewSymmetric) {
  // Ṁ is taken by central differences of M along q̇ (error O(ε²) |M'''| ~ 1e-12, ε = 1e-6), so
  // the check does not reuse the code's C; tolerance 1e-8 covers that and the rounding ε⁻¹ 1e-16.
  // Also C(q, q̇) q̇ from coriolis_forces equals the matrix form to rounding (1e-12).
  const TwoLinkArm arm;
  Rng rng(6);
  const double eps = 1e-6;
  for (int i = 0; i < 200; ++i) {
    const Vec<2> q(6.0 * (rng.uniform01() - 0.5), 6.0 * (rng.uniform01() - 0.5));
    const Vec<2> qdot(4.0 * (rng.uniform01() - 0.5), 4.0 * (rng.uniform01() - 0.5));
    const Mat<2> mdot = (arm.mass_matrix<double>(q + eps * qdot) - arm.mass_matrix<double>(q - eps * qdot)) / (2 * eps);
    const Mat<2> n = mdot - 2.0 * arm.coriolis_matrix(q, qdot);
    EXPECT_NEAR(n(0, 0), 0.0, 1e-8);
    EXPECT_NEAR(n(1, 1), 0.0, 1e-8);
    EXPECT_NEAR(n(0, 1) + n(1, 0), 0.0, 1e-8);
    EXPECT_LT((arm.coriolis_forces(q, qdot) - arm.coriolis_matrix(q, qdot) * qdot).norm(), 1e-12);
  }
}

TEST(TwoLinkArm, GravityIsTheGradientOfThePotential) {
  // Central differences again: tolerance 1e-7 (ε = 1e-6, |V'''| ~ 20).
  const TwoLinkArm arm;
  const Vec<2> q(0.4, -1.1);
  const double eps = 1e-6;
  for (int j = 0; j < 2; ++j) {
    const Vec<2> dq = eps * Vec<2>::Unit(j);
    EXPECT_NEAR(arm.gravity_forces(q)[j], (arm.potential_energy(q + dq) - arm.potential_energy(q - dq)) / (2 * eps),
                1e-7);
  }
}

TEST(TwoLinkArm, EnergyIsConservedWithoutFrictionOrInputOver10Seconds) {
  // A chaotic double-pendulum swing from rest at q = (0, 0) (both links horizontal). Bound:
  // relative drift 1e-10 of the energy scale (m1 lc1 + m2 l1 + m2 lc2) g = 19.6 J over 10 s, as
  // for the pendulum: RK4's local error ~h⁵ |x⁽⁵⁾| at h = 1e-5 over 1e6 steps, and the ~1e-15
  // velocity reset at each joint's velocity zero.
  const TwoLinkArm arm = frictionless_arm();
  TruthSimulator<TwoLinkArm> sim(arm, {});
  sim.reset(0.0, Vec<2>(0.0, 0.0), Vec<2>(0.0, 0.0));
  const double e0 = energy(arm, sim.q(), sim.qdot());
  const double scale = (arm.mass1 * arm.center1 + arm.mass2 * (arm.length1 + arm.center2)) * arm.gravity;
  double max_drift = 0.0, max_speed = 0.0;
  for (int k = 0; k < 10000; ++k) {
    sim.advance(1e-3, Vec<2>::Zero());
    max_drift = std::max(max_drift, std::abs(energy(arm, sim.q(), sim.qdot()) - e0) / scale);
    max_speed = std::max(max_speed, sim.qdot().norm());
  }
  EXPECT_LT(max_drift, 1e-10);
  EXPECT_GT(max_speed, 5.0);  // it really swung
}

TEST(TwoLinkArm, StuckElbowMakesTheArmARigidPendulum) {
  // Joint 2 with a static level far above any holding force it sees, joint 1 frictionless: the
  // coupled stuck-joint path must hold q2 exactly while link 1 swings, and the energy of the
  // locked arm (now a one-degree-of-freedom pendulum) is conserved to 1e-8 relative.
  TwoLinkArm arm = frictionless_arm();
  arm.joint_friction[1] = {.coulomb = 100.0};
  TruthSimulator<TwoLinkArm> sim(arm, {});
  sim.reset(0.0, Vec<2>(0.3, 0.7), Vec<2>(0.0, 0.0));
  const double e0 = energy(arm, sim.q(), sim.qdot());
  double lowest = sim.q()[0];
  for (int k = 0; k < 3000; ++k) {
    sim.advance(1e-3, Vec<2>::Zero());
    ASSERT_EQ(sim.q()[1], 0.7);
    ASSERT_EQ(sim.qdot()[1], 0.0);
    EXPECT_NEAR(energy(arm, sim.q(), sim.qdot()), e0, 1e-8 * 19.6);
    lowest = std::min(lowest, sim.q()[0]);
  }
  EXPECT_EQ(sim.mode(1), JointMode::kStuck);
  EXPECT_LT(lowest, -1.0);  // link 1 swung down
}

TEST(TwoLinkArm, ComputedTorqueTracksTheReferenceWithJointFriction) {
  // Computed torque with the exact M, C, G leaves only friction to the loop: ë + Kd ė + Kp e =
  // M⁻¹ P, so |e| <= |M⁻¹| |P| / Kp <= (1 / 0.066) · 0.55 / 400 = 0.021 rad after the transient
  // (|P| <= Fc + b |q̇| <= 0.55 N m, λ_min(M) >= 0.066). PD alone (no model) fights the gravity
  // load (m1 lc1 + m2 l1) g ≈ 14.7 N m as well: over 5 times more error.
  const TwoLinkArm arm;
  const auto run = [&](bool computed_torque) {
    TrackingController<TwoLinkArm> controller(
        arm, {.computed_torque = computed_torque, .kp = Vec<2>::Constant(400.0), .kd = Vec<2>::Constant(40.0)});
    const SampledRun<2> r = simulate_sampled(arm, controller, Estimate<2>{}, {.delta = 1e-3, .duration = 4.0});
    double max_error = 0.0;
    for (std::size_t k = 2000; k < r.samples.size(); ++k) {
      const double t = r.samples[k].t;
      max_error = std::max(max_error, (r.truth[k].q - Vec<2>::Constant(0.5 * std::sin(t))).cwiseAbs().maxCoeff());
    }
    return max_error;
  };
  const double ct = run(true), pd = run(false);
  EXPECT_LT(ct, 0.021);
  EXPECT_GT(pd, 5 * ct);
}

TEST(TwoLinkArm, ComputedTorqueFedTheSuperTwistingEstimateConverges) {
  // The n = 2 path end to end: the STO (9) with the arm's nominal model (dry friction omitted,
  // so f+ = max |M⁻¹ Fc| <= 0.5 / 0.066 ≈ 7.6), α = 30 and λ = 20 > λ_min = 17.2 of condition (5)
  // with q = 0.2, in the loop of a computed-torque controller fed its estimate, δ = 1e-4.
  // Theorem 2 gives |e2| <= γ2 δ after convergence; the bound 0.05 rad/s (γ2 = 500) is loose,
  // but a wrong Coriolis sign, a lost coordinate or an unstable loop exceeds it by orders.
  const TwoLinkArm arm;
  const PlantNominalModel<TwoLinkArm> model(arm, {});
  SuperTwistingObserver<PlantNominalModel<TwoLinkArm>> observer(model, {Vec<2>::Constant(30.0), Vec<2>::Constant(20.0)},
                                                                1e-4);
  TrackingController<TwoLinkArm> controller(arm, {});
  const Estimate<2> x0{Vec<2>(0.2, -0.1), Vec<2>::Zero()};
  const SampledRun<2> run = simulate_with_estimate_feedback(arm, controller, x0, {.delta = 1e-4, .duration = 3.0},
                                                            observer, Estimate<2>{.q = x0.q});
  double max_e2 = 0.0, max_tracking = 0.0;
  for (std::size_t k = 10000; k < run.samples.size(); ++k) {
    max_e2 = std::max(max_e2, (run.truth[k].qdot - run.fed_back[k].qdot).cwiseAbs().maxCoeff());
    const Vec<2> reference = Vec<2>::Constant(0.5 * std::sin(run.samples[k].t));
    max_tracking = std::max(max_tracking, (run.truth[k].q - reference).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_e2, 0.05) << "tracking " << max_tracking;
  // The friction bound of the test above with the default Kp = 100: 0.55 / 0.066 / 100 = 0.083,
  // plus the estimation error's share, Kd |e2| / Kp <= 0.01.
  EXPECT_LT(max_tracking, 0.093);
}

TEST(TwoLinkArm, MismatchedNominalModelIsThePerturbedPlant) {
  const TwoLinkArm arm;
  const auto model = mismatched_nominal_model(arm, {}, {.parameter_fraction = 0.1});
  EXPECT_DOUBLE_EQ(model.plant().mass1, 1.1);
  EXPECT_DOUBLE_EQ(model.plant().joint_friction[0].viscous, 0.11);
  EXPECT_EQ(model.plant().gravity, arm.gravity);
  EXPECT_THROW(mismatched_nominal_model(arm, {}, {.parameter_fraction = -1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
