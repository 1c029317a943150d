#include "identification/friction_identification.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "identification/log_generator.h"
#include "stobench/estimators/gain_design.h"
#include "stobench/estimators/super_twisting_observer.h"
#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/friction_joint.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/stribeck_friction.h"
#include "tests/identification/identification_test_logs.h"

namespace stobench {
namespace {

using testing::kIdentificationInput;
using testing::stribeck_joint;

SamplingOptions sampling(double duration) { return {.delta = 1e-3, .duration = duration, .truth = {}}; }

/// The paper's pendulum: J = 0.05, G = M g L / 2 = 0.2943, Fc = 0.25, b = 0.2.
IdentificationOptions pendulum_options() {
  IdentificationOptions o;
  o.fit_gravity = true;
  o.inertia = 0.1;  // a start twice the truth: the fit must find J itself
  return o;
}

double relative_error(double estimate, double truth) { return std::abs(estimate - truth) / std::abs(truth); }

TEST(NoiseFreeLog, CoulombViscousPendulumIsRecoveredTo1e6) {
  const Pendulum truth = Pendulum::paper();
  const GeneratedLog g = generate_log(truth, kIdentificationInput, sampling(10.0), {});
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
  const GeneratedLog g = generate_log(truth, kIdentificationInput, sampling(10.0), {});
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

TEST(IndependentSegments, RecoverTheTruthAndStopTheDriftOfALawThatMissesTheJoint) {
  // Each segment from its own state (link_segments = false, --independent-segments): on a noise-free
  // log of the right law the parameters are exact as with the linked segments (tolerance as above).
  IdentificationOptions o = pendulum_options();
  o.loss = RobustLoss::kNone;
  o.link_segments = false;
  const Pendulum truth = Pendulum::paper();
  const JointIdentification exact =
      identify(generate_log(truth, kIdentificationInput, sampling(3.0), {}).log, o).joints[0];
  EXPECT_LT(relative_error(exact.parameter("coulomb").value, truth.joint_friction.coulomb), 1e-6);
  EXPECT_LT(relative_error(exact.parameter("viscous").value, truth.joint_friction.viscous), 1e-6);
  EXPECT_LT(relative_error(exact.parameter("inertia").value, truth.inertia), 1e-6);
  // A Stribeck joint fitted as Coulomb–viscous: the linked segments are one free simulation, whose
  // drift from the missed dip builds up along it; independent segments start again from the log
  // every 100 samples, so their position residual is far smaller (measured: about 6 times).
  const GeneratedLog g = generate_log(stribeck_joint(), kIdentificationInput, sampling(3.0), {});
  IdentificationOptions cv;
  cv.inertia = 1.0;
  cv.loss = RobustLoss::kNone;
  const double linked = identify(g.log, cv).joints[0].position_residuals.rms;
  cv.link_segments = false;
  const double independent = identify(g.log, cv).joints[0].position_residuals.rms;
  EXPECT_LT(independent, 0.25 * linked) << independent << " rad against " << linked << " rad linked";
}

TEST(NoisyLogs, TrueValuesLieWithinTwoStandardErrorsInAbout95PercentOfSeeds) {
  const Pendulum truth = Pendulum::paper();
  const GeneratedLog clean = generate_log(truth, kIdentificationInput, sampling(4.0), {});
  const char* names[] = {"coulomb", "viscous", "inertia", "gravity"};
  const double values[] = {truth.joint_friction.coulomb, truth.joint_friction.viscous, truth.inertia,
                           0.5 * truth.mass * truth.gravity * truth.length};
  constexpr int kSeeds = 50;
  int covered[4] = {0, 0, 0, 0};
  int within_one[4] = {0, 0, 0, 0};
  for (int seed = 1; seed <= kSeeds; ++seed) {
    MotionLog log = clean.log;
    // σ = 1e-4 rad and a 1e-4 rad quantum (an encoder of ~63000 counts per turn).
    add_position_noise(log, {.position_std = 1e-4, .quantization = 1e-4, .seed = static_cast<uint64_t>(seed)});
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
  GeneratedLog g = generate_log(Pendulum::paper(), kIdentificationInput, sampling(4.0), {});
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
  MotionLog log = generate_log(truth, kIdentificationInput, sampling(4.0), {}).log;
  add_position_noise(log, {.position_std = 1e-4, .quantization = 1e-4, .seed = 3});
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
        simulate_sampled(truth, kIdentificationInput, Estimate<1>{}, {.delta = delta, .duration = 3.0, .truth = {}});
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

namespace stobench {
namespace {

/// The message of the identification's refusal (empty if it did not refuse).
std::string refusal(const MotionLog& log, const IdentificationOptions& o) {
  try {
    identify(log, o);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(NotIdentifiable, TheInformationMatrixNamesTheDirectionTheLogDoesNotDetermine) {
  // A joint that slides one way throughout (u = 1 ± 0.5 N m, v between about 1.3 and 6 rad/s):
  // the Coulomb force Fc sign(v) = Fc and the offset c are the same column, so only Fc + c is
  // determined; the weakest direction of the scaled information matrix is (Fc − c)/√2.
  const FrictionJoint<CoulombViscousFriction> truth{
      .inertia = 0.5, .gravity = 0.0, .offset = 0.0, .joint_friction = {.coulomb = 0.25, .viscous = 0.2}};
  const auto input = [](double t, const Vec<1>&, const Vec<1>&) {
    return Vec<1>(1.0 + 0.5 * std::sin(std::numbers::pi * t));
  };
  Estimate<1> x0;
  x0.qdot[0] = 3.0;
  const GeneratedLog g = generate_log(truth, input, sampling(4.0), {}, x0);
  IdentificationOptions o;
  o.fit_offset = true;
  const std::string message = refusal(g.log, o);
  RecordProperty("message", message);
  EXPECT_NE(message.find("not identifiable"), std::string::npos) << message;
  EXPECT_NE(message.find("0.71 coulomb"), std::string::npos) << message;
  EXPECT_NE(message.find("0.71 offset"), std::string::npos) << message;
  EXPECT_EQ(message.find("inertia"), std::string::npos) << message;  // J is determined
  EXPECT_NE(message.find("excite the joint more along that direction"), std::string::npos) << message;
}

TEST(NotIdentifiable, ALawTermTheLogDoesNotShowIsNamedAtItsBound) {
  // A Stribeck law fitted to a Coulomb–viscous pendulum by the equation error: no dip, so
  // Fs − Fc runs to its bound 0, where the Stribeck velocity has no effect (a zero column).
  const GeneratedLog g = generate_log(Pendulum::paper(), kIdentificationInput, sampling(4.0), {});
  IdentificationOptions o = pendulum_options();
  o.model = FrictionModel::kStribeck;
  o.simulation_error = false;
  const std::string message = refusal(g.log, o);
  RecordProperty("message", message);
  EXPECT_NE(message.find("condition number infinity"), std::string::npos) << message;
  EXPECT_NE(message.find("1 stribeck_velocity"), std::string::npos) << message;
  EXPECT_NE(message.find("the fit ended at the lower bound of static_minus_coulomb = 0"), std::string::npos) << message;
}

TEST(NotIdentifiable, AWellConditionedEquationErrorFitIsNotRefused) {
  // The equation error alone on a noisy log (σ = 1e-4 rad, 1e-4 rad quanta, 1 % spikes of
  // 0.02 rad, as in the published example): its information matrix, scaled to unit columns, has
  // a condition number of about 20, but ceres::Covariance's rank test on the unscaled Jacobian
  // (a Stribeck velocity near 1e-9 beside forces near 0.3) refused it as not identifiable.
  MotionLog log = generate_log(stribeck_joint(), kIdentificationInput, sampling(10.0), {}).log;
  add_position_noise(
      log, {.position_std = 1e-4, .quantization = 1e-4, .outlier_fraction = 0.01, .outlier_size = 0.02, .seed = 1});
  IdentificationOptions o;
  o.model = FrictionModel::kStribeck;
  o.simulation_error = false;
  EXPECT_EQ(refusal(log, o), "");
  const JointIdentification id = identify(log, o).joints[0];
  for (const char* name : {"coulomb", "static_minus_coulomb", "stribeck_velocity", "viscous", "inertia"}) {
    const double se = id.parameter(name).standard_error;
    EXPECT_TRUE(std::isfinite(se) && se > 0.0) << name << ": " << se;
  }
}

}  // namespace
}  // namespace stobench
