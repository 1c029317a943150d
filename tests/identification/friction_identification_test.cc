#include "identification/friction_identification.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "stobench/estimators/gain_design.h"
#include "stobench/estimators/super_twisting_observer.h"
#include "identification/log_generator.h"
#include "stobench/plants/friction_joint.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/stribeck_friction.h"

namespace stobench {
namespace {

// The logs: 1 ms sampling, a multisine of 1 N m RMS from 0.25 to 1.5 Hz (identification/log_generator.h).
const MultisineInput<1> kInput = schroeder_multisine<1>(1.0, 0.25, 6);

SamplingOptions sampling(double duration) { return {.delta = 1e-3, .duration = duration, .truth = {}}; }

/// The paper's pendulum: J = 0.05, G = M g L / 2 = 0.2943, Fc = 0.25, b = 0.2.
IdentificationOptions pendulum_options() {
  IdentificationOptions o;
  o.fit_gravity = true;
  o.inertia = 0.1;  // a start twice the truth: the fit must find J itself
  return o;
}

/// A joint with Stribeck friction whose Stribeck velocity (0.2 rad/s) is well inside the
/// logged velocities (max ~1.4 rad/s).
FrictionJoint<StribeckFriction> stribeck_joint() {
  return {.inertia = 0.5,
          .gravity = 0.0,
          .offset = 0.0,
          .joint_friction = {.coulomb = 0.25, .static_friction = 0.4, .stribeck_velocity = 0.2, .viscous = 0.2}};
}

double relative_error(double estimate, double truth) { return std::abs(estimate - truth) / std::abs(truth); }

TEST(NoiseFreeLog, CoulombViscousPendulumIsRecoveredTo1e6) {
  const Pendulum truth = Pendulum::paper();
  const GeneratedLog g = generate_log(truth, kInput, sampling(10.0), {});
  const JointIdentification id = identify(g.log, pendulum_options()).joints[0];
  // On sliding segments the fitted model is the simulated one; what is left is the RK4 error of
  // one step per millisecond against the truth's 1e-5 s steps, ~(ω δ)^4 with ω ~ 5 /s: ~1e-9.
  constexpr double kTolerance = 1e-6;
  EXPECT_LT(relative_error(id.parameter("coulomb").value, truth.joint_friction.coulomb), kTolerance);
  EXPECT_LT(relative_error(id.parameter("viscous").value, truth.joint_friction.viscous), kTolerance);
  EXPECT_LT(relative_error(id.parameter("inertia").value, truth.inertia), kTolerance);
  EXPECT_LT(relative_error(id.parameter("gravity").value, 0.5 * truth.mass * truth.gravity * truth.length), kTolerance);
  // The Coulomb–viscous law fits no static level, so none is derived.
  EXPECT_THROW(id.parameter("static_friction"), std::invalid_argument);
}

TEST(NoiseFreeLog, StribeckJointIsRecoveredTo1e6) {
  const FrictionJoint<StribeckFriction> truth = stribeck_joint();
  const GeneratedLog g = generate_log(truth, kInput, sampling(10.0), {});
  IdentificationOptions o;
  o.model = FrictionModel::kStribeck;
  o.inertia = 1.0;
  const JointIdentification id = identify(g.log, o).joints[0];
  constexpr double kTolerance = 1e-6;  // as for the pendulum
  const StribeckFriction& f = truth.joint_friction;
  EXPECT_LT(relative_error(id.parameter("coulomb").value, f.coulomb), kTolerance);
  EXPECT_LT(relative_error(id.parameter("static_friction").value, f.static_friction), kTolerance);
  EXPECT_LT(relative_error(id.parameter("stribeck_velocity").value, f.stribeck_velocity), kTolerance);
  EXPECT_LT(relative_error(id.parameter("viscous").value, f.viscous), kTolerance);
  EXPECT_LT(relative_error(id.parameter("inertia").value, truth.inertia), kTolerance);
}

TEST(NoisyLogs, TrueValuesLieWithinTwoStandardErrorsInAbout95PercentOfSeeds) {
  const Pendulum truth = Pendulum::paper();
  const GeneratedLog clean = generate_log(truth, kInput, sampling(4.0), {});
  const char* names[] = {"coulomb", "viscous", "inertia", "gravity"};
  const double values[] = {truth.joint_friction.coulomb, truth.joint_friction.viscous, truth.inertia,
                           0.5 * truth.mass * truth.gravity * truth.length};
  constexpr int kSeeds = 50;
  int covered[4] = {0, 0, 0, 0};
  int within_one[4] = {0, 0, 0, 0};
  for (int seed = 1; seed <= kSeeds; ++seed) {
    MotionLog log = clean.log;
    // σ = 1e-4 rad and a 1e-4 rad quantum (an encoder of ~63000 counts per turn).
    add_position_noise(log, {.position_std = 1e-4,
                             .quantization = 1e-4,
                             .outlier_fraction = 0.0,
                             .outlier_size = 0.0,
                             .seed = static_cast<uint64_t>(seed)});
    const JointIdentification id = identify(log, pendulum_options()).joints[0];
    for (int i = 0; i < 4; ++i) {
      const ParameterEstimate& p = id.parameter(names[i]);
      covered[i] += std::abs(p.value - values[i]) <= 2.0 * p.standard_error ? 1 : 0;
      within_one[i] += std::abs(p.value - values[i]) <= p.standard_error ? 1 : 0;
    }
  }
  for (int i = 0; i < 4; ++i) {
    // An honest covariance covers 95.4 % within ±2σ (47.7 of 50, binomial sd 1.5): 85 % (42.5)
    // is 3.5 sd below. Too large a covariance would pass that too, so ±1σ, which covers 68.3 %
    // (34.1, sd 3.3), must not cover more than 90 % (45, 3.3 sd above).
    RecordProperty(
        names[i], std::to_string(covered[i]) + " within 2 sigma, " + std::to_string(within_one[i]) + " within 1 sigma");
    EXPECT_GE(covered[i], 43) << names[i] << " within ±2σ in " << covered[i] << " of " << kSeeds;
    EXPECT_LE(within_one[i], 45) << names[i] << " within ±1σ in " << within_one[i] << " of " << kSeeds;
  }
}

}  // namespace
}  // namespace stobench

namespace stobench {
namespace {

/// The largest relative error over the pendulum's four parameters.
double worst_relative_error(const JointIdentification& id) {
  const Pendulum p = Pendulum::paper();
  return std::max({relative_error(id.parameter("coulomb").value, p.joint_friction.coulomb),
                   relative_error(id.parameter("viscous").value, p.joint_friction.viscous),
                   relative_error(id.parameter("inertia").value, p.inertia),
                   relative_error(id.parameter("gravity").value, 0.5 * p.mass * p.gravity * p.length)});
}

TEST(Outliers, RobustLossRecoversWithin5PercentAndPlainLeastSquaresIsWorse) {
  GeneratedLog g = generate_log(Pendulum::paper(), kInput, sampling(4.0), {});
  // 1 % of the samples carry a +0.05 rad spike (a sensor glitch, 500 noise σ).
  add_position_noise(
      g.log, {.position_std = 1e-4, .quantization = 0.0, .outlier_fraction = 0.01, .outlier_size = 0.05, .seed = 11});
  IdentificationOptions robust = pendulum_options();
  robust.loss = RobustLoss::kHuber;
  IdentificationOptions plain = pendulum_options();
  plain.loss = RobustLoss::kNone;
  const double robust_error = worst_relative_error(identify(g.log, robust).joints[0]);
  const double plain_error = worst_relative_error(identify(g.log, plain).joints[0]);
  RecordProperty("robust_error", std::to_string(robust_error));
  RecordProperty("plain_error", std::to_string(plain_error));
  EXPECT_LT(robust_error, 0.05);
  // "Visibly worse": plain least squares misses by more than 5 times the robust fit (the spikes
  // pull every segment's trajectory up; the Huber weights drop them).
  EXPECT_GT(plain_error, 5.0 * robust_error);
}

}  // namespace
}  // namespace stobench

namespace stobench {
namespace {

TEST(FPlusEndToEnd, BoundsTheTrueUnknownPartAndTheDerivedGainsMakeTheObserverConverge) {
  const Pendulum truth = Pendulum::paper();
  MotionLog log = generate_log(truth, kInput, sampling(4.0), {}).log;
  add_position_noise(
      log, {.position_std = 1e-4, .quantization = 1e-4, .outlier_fraction = 0.0, .outlier_size = 0.0, .seed = 3});
  const JointIdentification id = identify(log, pendulum_options()).joints[0];
  const double f_plus = id.f_plus.total;
  const SuperTwistingGains gains = id.gains[0].gains;  // condition (5)
  ASSERT_TRUE(id.gains[0].check.satisfied);

  // The observer knows the identified J, G sin q and σ2 q̇ (nominal_viscous), not the dry part.
  const double j_hat = id.parameter("inertia").value;
  const double g_hat = id.parameter("gravity").value;
  const Pendulum identified{
      .mass = 1.0,
      .gravity = 2.0 * g_hat,
      .length = 1.0,
      .inertia = j_hat,
      .joint_friction = {.coulomb = id.parameter("coulomb").value, .viscous = id.parameter("viscous").value}};
  using Model = PlantNominalModel<Pendulum>;
  const Model model(
      identified,
      NominalTerms{.gravity = true, .viscous_friction = true, .dry_friction = false, .dry_friction_sign = {}});
  struct Outcome {
    double worst_unknown = 0.0;  ///< max of condition (5)'s left side over the run
    double worst_e2_late = 0.0;  ///< max |e2| after 1 s
    double max_speed = 0.0;
  };
  // The same kind of run as the log, sampled every δ, the observer started at rest (as f+ assumes).
  const auto observe = [&](double delta) {
    SuperTwistingObserver<Model> observer(model, {Vec<1>(gains.alpha), Vec<1>(gains.lambda)}, delta);
    const SampledRun<1> run =
        simulate_sampled(truth, kInput, Estimate<1>{}, {.delta = delta, .duration = 3.0, .truth = {}});
    observer.reset(Estimate<1>{});
    Outcome o;
    for (std::size_t k = 0; k < run.samples.size(); ++k) {
      const Sample<1>& s = run.samples[k];
      const Estimate<1>& x = run.truth[k];
      const Estimate<1> xhat = observer.step(s);
      // |f(t,x1,x2,u) − f(t,x1,x̂2,u) + ξ|: the true acceleration minus the observer's model at
      // (y, x̂2). A stuck joint (q̇ = 0) has q̈ = 0.
      const double v = x.qdot[0];
      const double true_acc =
          v == 0.0 ? 0.0 : (s.u[0] - truth.joint_friction.force(v) - truth.gravity_forces(x.q)[0]) / truth.inertia;
      o.worst_unknown = std::max(o.worst_unknown, std::abs(true_acc - model.acceleration(s.t, s.y, xhat.qdot, s.u)[0]));
      o.max_speed = std::max(o.max_speed, std::abs(v));
      if (s.t >= 1.0) o.worst_e2_late = std::max(o.worst_e2_late, std::abs(x.qdot[0] - xhat.qdot[0]));
    }
    return o;
  };
  const Outcome coarse = observe(1e-4);
  const Outcome fine = observe(1e-5);
  RecordProperty("f_plus", std::to_string(f_plus));
  RecordProperty("worst_unknown", std::to_string(fine.worst_unknown));
  RecordProperty("e2_after_1s",
                 std::to_string(coarse.worst_e2_late) + " at 1e-4, " + std::to_string(fine.worst_e2_late) + " at 1e-5");
  EXPECT_LE(coarse.worst_unknown, f_plus);
  EXPECT_LE(fine.worst_unknown, f_plus);
  // Converged, in the sense of Theorem 2: after the transient |e2| <= γ2 δ, first order in δ, so
  // a tenth of δ gives about a tenth of the error (band [1/20, 1/5] for the max over a finite
  // run), and at δ = 1e-5 it is below 1 % of the largest speed.
  const double ratio = fine.worst_e2_late / coarse.worst_e2_late;
  EXPECT_GT(ratio, 0.05);
  EXPECT_LT(ratio, 0.2);
  EXPECT_LT(fine.worst_e2_late, 0.01 * fine.max_speed);
}

}  // namespace
}  // namespace stobench
