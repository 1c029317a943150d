// Identification when the truth is not the fitted law: logs of a LuGre joint and of a Stribeck
// joint, fitted with the Coulomb–viscous law (and LuGre with the Stribeck law), across noise
// seeds. The truth is recorded every 0.1 ms, ten times finer than the log.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "identification/friction_identification.h"
#include "identification/log_generator.h"
#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/friction_joint.h"
#include "stobench/plants/lugre_friction.h"
#include "stobench/plants/stribeck_friction.h"
#include "stobench/plants/truth_simulator.h"
#include "tests/identification/identification_test_logs.h"

namespace stobench {
namespace {

// The logs of friction_identification_test.cc (tests/identification/identification_test_logs.h);
// 4 s of them.
using testing::kIdentificationInput;
using testing::kStribeckFriction;
using testing::stribeck_joint;
constexpr double kDelta = 1e-3;
constexpr double kDuration = 4.0;
constexpr int kTruthPointsPerSample = 10;

/// A state of the truth between two samples, with its true acceleration and the held input.
struct TruthPoint {
  double q, qdot, qddot, u;
};

struct MismatchLog {
  MotionLog log;
  std::vector<TruthPoint> truth;
};

/// Runs plant under kIdentificationInput held over each sample interval, logging y = q exactly
/// (the noise is added per seed) and recording the truth kTruthPointsPerSample times per interval.
template <class Law>
MismatchLog simulate(const FrictionJoint<Law>& plant) {
  TruthSimulator<FrictionJoint<Law>> sim(plant, TruthIntegratorOptions{});
  sim.reset(0.0, Vec<1>::Zero(), Vec<1>::Zero());
  MismatchLog m;
  m.log.q.assign(1, {});
  m.log.u.assign(1, {});
  m.log.step = kDelta;
  const long samples = std::lround(kDuration / kDelta) + 1;
  const auto record = [&](double u) {
    // Stuck (a static law's exact stick): q̈ = 0; otherwise J q̈ = u − F.
    const bool stuck = !DynamicFriction<Law> && sim.mode(0) == JointMode::kStuck;
    const double qddot = stuck ? 0.0 : (u - sim.friction_force()[0]) / plant.inertia;
    m.truth.push_back({sim.q()[0], sim.qdot()[0], qddot, u});
  };
  for (long k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * kDelta;
    const Vec<1> u = kIdentificationInput(t, sim.q(), sim.qdot());
    m.log.t.push_back(t);
    m.log.q[0].push_back(sim.q()[0]);
    m.log.u[0].push_back(u[0]);
    if (k + 1 == samples) break;
    for (int i = 0; i < kTruthPointsPerSample; ++i) {
      record(u[0]);
      sim.advance(kDelta / kTruthPointsPerSample, u);
    }
  }
  return m;
}

FrictionJoint<LuGreFriction> lugre_joint() {
  // The LuGre joint: σ0 = 1e5, σ1 = 300 and the Stribeck levels above.
  return {.inertia = 0.5,
          .gravity = 0.0,
          .offset = 0.0,
          .joint_friction = {.bristle_stiffness = 1e5, .bristle_damping = 300.0, .steady_state = kStribeckFriction}};
}

/// The quantity f+ must bound, along the run: the largest |q̈ − f̂(q, q̇, u)| of the observer's
/// model f̂ = (u − σ̂2 q̇) / Ĵ at the estimate, plus σ̂2 v_range / Ĵ for its velocity error
/// |e2| <= v_range (condition (5)'s left side, maximal over |e2| <= v_range since f̂ is linear in e2).
double true_bound(const std::vector<TruthPoint>& truth, const JointIdentification& id) {
  const double j = id.parameter("inertia").value;
  const double viscous = id.parameter("viscous").value;
  double worst = 0.0;
  for (const TruthPoint& p : truth) {
    if (std::abs(p.qdot) > id.f_plus.velocity_range) continue;
    worst = std::max(worst, std::abs(p.qddot - (p.u - viscous * p.qdot) / j));
  }
  return worst + viscous * id.f_plus.velocity_range / j;
}

/// The same at the resolution of the log: the true q̈ as the reference smoother sees it, the
/// quadratic Savitzky–Golay acceleration of the noise-free positions over 2m+1 samples
///   a_k = 2 Σ p2(i) q_{k+i} / (h² Σ p2(i)²),  p2(i) = i² − m(m+1)/3,
/// against the model at the true velocity and the input held on either side of t_k.
double resolved_bound(const MismatchLog& m, const JointIdentification& id, int half_width) {
  const double j = id.parameter("inertia").value;
  const double viscous = id.parameter("viscous").value;
  const std::vector<double>& q = m.log.q[0];
  const std::vector<double>& u = m.log.u[0];
  const double mean_i2 = half_width * (half_width + 1) / 3.0;
  double s2 = 0.0;
  for (int i = -half_width; i <= half_width; ++i) s2 += (i * i - mean_i2) * (i * i - mean_i2);
  double worst = 0.0;
  for (std::size_t k = half_width; k + half_width < q.size(); ++k) {
    const double v = m.truth[k * kTruthPointsPerSample].qdot;
    if (std::abs(v) > id.f_plus.velocity_range) continue;
    double a = 0.0;
    for (int i = -half_width; i <= half_width; ++i) a += (i * i - mean_i2) * q[k + i];
    a *= 2.0 / (kDelta * kDelta * s2);
    worst = std::max(worst, std::abs(a - (0.5 * (u[k - 1] + u[k]) - viscous * v) / j));
  }
  return worst + viscous * id.f_plus.velocity_range / j;
}

struct Case {
  const char* name;
  const MismatchLog* log;
  FrictionModel model;
  /// The truth's friction leaves the fitted law (a Stribeck dip fitted as Coulomb): then the law's
  /// own bound, without the residual margin, must fall short of the truth (the margin is needed).
  bool law_misses_the_steady_state;
  /// The truth's q̈ has no episode shorter than the reference window that the smoother cannot
  /// resolve (LuGre's has: the bristle's σ1 ż overshoot at a reversal, about 3 ms).
  bool resolvable_at_full_resolution;
};

// f+ must bound condition (5)'s left side along the run as the log resolves it (resolved_bound),
// and not more than 1.5 times it (measured: 1.10 to 1.13; the margin adds 3 standard deviations
// of the reference's noise, 0.03 rad/s² here, to a noisy maximum). LuGre's reversal overshoot (q̈ off the steady state
// by up to 1.2 rad/s² for about 3 ms) moves the position by about 1e-6 rad, a hundredth of the sensor noise: no log of
// this sensor shows it, so the full-resolution bound is asserted only where the truth has no such
// episode, and its ratio is recorded for the others.
TEST(ModelMismatch, FPlusBoundsTheTruthAsTheLogResolvesItInEverySeed) {
  const MismatchLog lugre = simulate(lugre_joint());
  const MismatchLog stribeck = simulate(stribeck_joint());
  const Case cases[] = {{"lugre_as_coulomb_viscous", &lugre, FrictionModel::kCoulombViscous, true, false},
                        {"stribeck_as_coulomb_viscous", &stribeck, FrictionModel::kCoulombViscous, true, true},
                        {"lugre_as_stribeck", &lugre, FrictionModel::kStribeck, false, false}};
  constexpr int kSeeds = 4;
  constexpr double kLoosestRatio = 1.5;
  for (const Case& c : cases) {
    double lowest = 1e300, highest = 0.0, lowest_full = 1e300;
    for (int seed = 1; seed <= kSeeds; ++seed) {
      MotionLog log = c.log->log;
      // σ = 1e-4 rad and a 1e-4 rad quantum, as in friction_identification_test.cc.
      add_position_noise(log, {.position_std = 1e-4, .quantization = 1e-4, .seed = static_cast<uint64_t>(seed)});
      IdentificationOptions o;
      o.model = c.model;
      const JointIdentification id = identify(log, o).joints[0];
      const FPlusBound& f = id.f_plus;
      const double resolved = resolved_bound(*c.log, id, o.reference_half_width);
      const double full = true_bound(c.log->truth, id);
      EXPECT_GE(f.total, resolved) << c.name << ", seed " << seed;
      EXPECT_LE(f.total, kLoosestRatio * resolved) << c.name << ", seed " << seed;
      if (c.resolvable_at_full_resolution) {
        EXPECT_GE(f.total, full) << c.name << ", seed " << seed;
      }
      if (c.law_misses_the_steady_state) {
        EXPECT_LT(f.total - f.residual_margin, resolved) << c.name << ", seed " << seed << ": the law alone covers it";
      }
      lowest = std::min(lowest, f.total / resolved);
      highest = std::max(highest, f.total / resolved);
      lowest_full = std::min(lowest_full, f.total / full);
    }
    RecordProperty(c.name, "f+ / resolved true bound " + std::to_string(lowest) + " to " + std::to_string(highest) +
                               ", f+ / full-resolution true bound >= " + std::to_string(lowest_full));
  }
}

}  // namespace
}  // namespace stobench

namespace stobench {
namespace {

// The robust (sandwich) standard errors where the law is wrong, against the pseudo-true value:
// what the chosen law converges to on the noise-free truth, the fit of the same log without its
// sensor noise (the best the law can do on this motion; the physical truth has no value of a
// law it is not). Over 20 noise seeds of the LuGre joint's log fitted as Coulomb–viscous, the
// robust ±2σ must cover the pseudo-true value in at least 17: an honest 95.4 % interval covers
// fewer with probability 1.2 % (binomial, n = 20). The classical ±2σ covers it in none for Fc and
// σ2 (measured: 0, 0 and 13 of 20 for Fc, σ2 and J), so the case does tell them apart. What moves
// the noisy fits from the pseudo-true value is mostly one shift common to all seeds (Fc +0.0017,
// σ2 −0.0016, 6 classical σ; their spread over seeds is the classical σ): the Huber loss, whose
// scale follows the residuals, weighs the law's misfit differently once there is noise. The
// robust σ, 5 times the classical, covers that shift (|shift| / robust σ from 0.8 to 1.6).
TEST(ModelMismatch, RobustStandardErrorsCoverThePseudoTrueValueWhereTheClassicalDoNot) {
  const MismatchLog lugre = simulate(lugre_joint());
  IdentificationOptions o;
  o.model = FrictionModel::kCoulombViscous;
  const JointIdentification pseudo_true = identify(lugre.log, o).joints[0];
  const char* names[] = {"coulomb", "viscous", "inertia"};
  constexpr int kSeeds = 20;
  constexpr int kLeastCovered = 17;
  int robust[3] = {}, classical[3] = {};
  for (int seed = 1; seed <= kSeeds; ++seed) {
    MotionLog log = lugre.log;
    add_position_noise(log, {.position_std = 1e-4, .quantization = 1e-4, .seed = static_cast<uint64_t>(seed)});
    const JointIdentification id = identify(log, o).joints[0];
    for (int i = 0; i < 3; ++i) {
      const ParameterEstimate& p = id.parameter(names[i]);
      const double error = std::abs(p.value - pseudo_true.parameter(names[i]).value);
      ASSERT_TRUE(p.robust_standard_error.has_value()) << names[i];
      robust[i] += error <= 2.0 * *p.robust_standard_error ? 1 : 0;
      classical[i] += error <= 2.0 * p.standard_error ? 1 : 0;
    }
  }
  for (int i = 0; i < 3; ++i) {
    RecordProperty(names[i], "within 2 sigma in " + std::to_string(robust[i]) + " (robust), " +
                                 std::to_string(classical[i]) + " (classical) of " + std::to_string(kSeeds));
    EXPECT_GE(robust[i], kLeastCovered) << names[i];
  }
  EXPECT_LT(classical[0], kLeastCovered) << "the classical errors cover the pseudo-true value: no mismatch to test";
}

// Where the law is the joint's, the residuals are white and the sandwich must agree with the
// classical covariance, which is right there (NoisyLogs in friction_identification_test.cc): the
// ratio of the standard errors within [0.5, 2] (measured: 0.70, 0.69 and 0.73 for Fc, σ2 and J).
TEST(ModelMismatch, RobustStandardErrorsAgreeWithTheClassicalWhereTheLawIsRight) {
  const FrictionJoint<CoulombViscousFriction> joint{
      .inertia = 0.5, .gravity = 0.0, .offset = 0.0, .joint_friction = {.coulomb = 0.25, .viscous = 0.2}};
  MotionLog log = simulate(joint).log;
  add_position_noise(log, {.position_std = 1e-4, .quantization = 1e-4, .seed = 1});
  const JointIdentification id = identify(log, IdentificationOptions{}).joints[0];
  for (const char* name : {"coulomb", "viscous", "inertia"}) {
    const ParameterEstimate& p = id.parameter(name);
    ASSERT_TRUE(p.robust_standard_error.has_value()) << name;
    const double ratio = *p.robust_standard_error / p.standard_error;
    RecordProperty(name, "robust / classical standard error " + std::to_string(ratio));
    EXPECT_GT(ratio, 0.5) << name;
    EXPECT_LT(ratio, 2.0) << name;
  }
}

/// The first 2 s of a log (half the multisine's period): a cheaper test.
MotionLog first_two_seconds(MotionLog log) {
  const auto n = static_cast<std::size_t>(std::lround(2.0 / kDelta) + 1);
  log.t.resize(n);
  log.q[0].resize(n);
  log.u[0].resize(n);
  return log;
}

/// The warnings of an identification and its comparison of the laws, joined (for the messages).
std::string joined_warnings(const Identification& id) {
  std::string all;
  for (const std::string& w : id.warnings) all += w + "\n";
  return all;
}

// A LuGre joint (a Stribeck dip in its steady state) fitted as Coulomb–viscous: the misfit runs
// along each segment, so the residuals are not white, and the Stribeck law fits clearly better;
// both are warnings. A Coulomb–viscous joint fitted as Coulomb–viscous has neither: its residuals
// are white (the test's p-value threshold 1e-3 is passed by white residuals in 99.9 % of logs) and
// the Stribeck law gains nothing worth its two parameters. Measured: p = 0.08 for the matched log;
// for LuGre Q = 3478 (lag-1 autocorrelation 0.54) and a BIC lower by 1254 for the Stribeck law.
TEST(ModelAdequacy, ALuGreLogFittedAsCoulombViscousWarnsAndAMatchedLogDoesNot) {
  const LogNoise noise{.position_std = 1e-4, .quantization = 1e-4, .seed = 1};
  MotionLog lugre = first_two_seconds(simulate(lugre_joint()).log);
  add_position_noise(lugre, noise);
  const FrictionJoint<CoulombViscousFriction> joint{
      .inertia = 0.5, .gravity = 0.0, .offset = 0.0, .joint_friction = {.coulomb = 0.25, .viscous = 0.2}};
  MotionLog matched = first_two_seconds(simulate(joint).log);
  add_position_noise(matched, noise);
  IdentificationOptions o;
  o.model = FrictionModel::kCoulombViscous;

  Identification wrong = identify(lugre, o);
  compare_laws(lugre, wrong);
  const std::string warnings = joined_warnings(wrong);
  RecordProperty("lugre_warnings", warnings);
  EXPECT_NE(warnings.find("joint 0: the position residuals are not white"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("joint 0: the stribeck law fits the log clearly better than the chosen coulomb_viscous"),
            std::string::npos)
      << warnings;
  ASSERT_EQ(wrong.joints[0].laws.size(), 2u);
  EXPECT_EQ(wrong.joints[0].laws[1].model, "stribeck");

  Identification right = identify(matched, o);
  compare_laws(matched, right);
  RecordProperty("matched_p_value", std::to_string(right.joints[0].whiteness.p_value));
  RecordProperty("lugre_p_value", std::to_string(wrong.joints[0].whiteness.p_value));
  EXPECT_TRUE(right.joints[0].whiteness.tested);
  EXPECT_EQ(joined_warnings(right), "");
}

// A Stribeck law fitted to a Coulomb–viscous joint: there is no dip for the equation error to
// place, so the shooting fit restarts from the initial guess. Here both starts end in one minimum
// (residual sums of squares within 0.05 %, measured), so nothing may be called a local minimum;
// the same fit with the restart's sum of squares raised by half must be, naming both sums.
TEST(Restarts, LocalMinimaAreReportedOnlyWhereTheStartsDisagree) {
  const FrictionJoint<CoulombViscousFriction> joint{
      .inertia = 0.5, .gravity = 0.0, .offset = 0.0, .joint_friction = {.coulomb = 0.25, .viscous = 0.2}};
  MotionLog log = simulate(joint).log;
  add_position_noise(log, {.position_std = 1e-4, .quantization = 1e-4, .seed = 3});
  IdentificationOptions o;
  o.model = FrictionModel::kStribeck;
  Identification id = identify(log, o);
  const std::vector<FitStart>& starts = id.joints[0].starts;
  ASSERT_EQ(starts.size(), 2u) << "the fit did not restart";
  RecordProperty("restart_over_first",
                 std::to_string(starts[1].residual_sum_of_squares / starts[0].residual_sum_of_squares));
  EXPECT_NE(starts[0].kept, starts[1].kept);
  EXPECT_NEAR(starts[1].residual_sum_of_squares / starts[0].residual_sum_of_squares, 1.0, kDistinctMinima);
  for (const std::string& w : id.warnings) EXPECT_EQ(w.find("local minima"), std::string::npos) << w;

  id.warnings.clear();
  id.joints[0].starts[1].residual_sum_of_squares = 1.5 * starts[0].residual_sum_of_squares;
  warn_of_distinct_minima(id);
  ASSERT_EQ(id.warnings.size(), 1u);
  const std::string& w = id.warnings[0];
  EXPECT_NE(w.find("joint 0: local minima"), std::string::npos) << w;
  EXPECT_NE(w.find("from the equation error's estimate: residual sum of squares"), std::string::npos) << w;
  EXPECT_NE(w.find("from the initial guess: residual sum of squares"), std::string::npos) << w;
  EXPECT_NE(w.find("stribeck_velocity"), std::string::npos) << w;
}

}  // namespace
}  // namespace stobench
