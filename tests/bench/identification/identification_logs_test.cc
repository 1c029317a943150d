// Logs simulated from scenario files (bench/identification/identification_logs.h): they read back with the log
// reader, hold every joint, and identify the plant that made them.

#include "bench/identification/identification_logs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bench/io/json_reader.h"
#include "bench/study/scenario.h"
#include "identification/friction_identification.h"
#include "identification/log_csv.h"

namespace stobench {
namespace {

double relative_error(double estimate, double truth) { return std::abs(estimate - truth) / std::abs(truth); }

TEST(SimulatedLog, BuiltInStribeckJointReadsBackAndIdentifiesItsFrictionTo1e6) {
  const nlohmann::json scenario = *built_in_log_scenario("stribeck_joint");
  const SimulatedLog simulated = simulate_log(scenario, "stribeck_joint", {});
  const MotionLog log = parse_log_csv(simulated_log_csv(simulated), "log.csv");
  ASSERT_EQ(log.joints(), 1);
  ASSERT_EQ(log.samples(), 10001);  // 10 s every 1 ms, both ends
  IdentificationOptions o;
  o.model = FrictionModel::kStribeck;
  const JointIdentification id = identify(log, o).joints[0];
  // Noise-free, the shooting fit on sliding segments is the simulated model itself; what is left
  // is RK4 at one step per millisecond against the truth's 1e-5 s steps, ~1e-9 (as the
  // noise-free tests of friction_identification_test.cc).
  constexpr double kTolerance = 1e-6;
  const nlohmann::json& f = scenario["plant"]["friction"];
  EXPECT_LT(relative_error(id.parameter("coulomb").value, f["coulomb"].get<double>()), kTolerance);
  EXPECT_LT(relative_error(id.parameter("static_friction").value, f["static_friction"].get<double>()), kTolerance);
  EXPECT_LT(relative_error(id.parameter("stribeck_velocity").value, f["stribeck_velocity"].get<double>()), kTolerance);
  EXPECT_LT(relative_error(id.parameter("viscous").value, f["viscous"].get<double>()), kTolerance);
  EXPECT_LT(relative_error(id.parameter("inertia").value, scenario["plant"]["mass"].get<double>()), kTolerance);
}

TEST(SimulatedLog, NoisyScenarioIdentifiesWithinFourStandardErrors) {
  // The paper's pendulum through a scenario's sensor: Gaussian σ = 1e-4 rad and an encoder of
  // 65536 counts per turn (~1e-4 rad).
  nlohmann::json scenario = *built_in_log_scenario("pendulum");
  scenario["sampling"]["duration"] = 4.0;
  scenario["measurement"] = {{"noise", {{"kind", "gaussian"}, {"std", 1e-4}}},
                             {"quantization", {{"counts_per_revolution", 65536}}}};
  const MotionLog log = parse_log_csv(simulated_log_csv(simulate_log(scenario, "pendulum", {})), "log.csv");
  IdentificationOptions o;
  o.fit_gravity = true;
  o.inertia = 0.1;
  const JointIdentification id = identify(log, o).joints[0];
  // The covariance is honest to ~95 % at ±2σ (friction_identification_test.cc); one seed lies
  // within ±4σ with probability 1 − 6e-5.
  const double fc = id.parameter("coulomb").value, fc_se = id.parameter("coulomb").standard_error;
  const double b = id.parameter("viscous").value, b_se = id.parameter("viscous").standard_error;
  EXPECT_LT(std::abs(fc - 0.25), 4.0 * fc_se) << fc << " +- " << fc_se;
  EXPECT_LT(std::abs(b - 0.2), 4.0 * b_se) << b << " +- " << b_se;
}

TEST(SimulatedLog, TwoJointPlantWritesNumberedColumnsThatReadBackExactly) {
  nlohmann::json scenario = *built_in_log_scenario("pendulum");
  scenario["plant"] = {{"type", "two_link_arm"}};
  scenario["initial_state"] = {{"q", {0.3, -0.2}}, {"qdot", {0.0, 0.0}}};
  scenario["controller"] = {{"type", "tracking"}};
  scenario["sampling"]["duration"] = 0.2;
  SimulatedLogOptions with_velocity;
  with_velocity.with_velocity = true;
  const SimulatedLog simulated = simulate_log(scenario, "arm.json", with_velocity);
  const std::string csv = simulated_log_csv(simulated);
  EXPECT_NE(csv.find("t [s],q0 [rad],q1 [rad],u0 [N m],u1 [N m],qdot0 [rad/s],qdot1 [rad/s]\n"), std::string::npos);
  const MotionLog log = parse_log_csv(csv, "log.csv");
  ASSERT_EQ(log.joints(), 2);
  ASSERT_EQ(log.samples(), simulated.run.log.samples());
  // A perfect sensor logs the true state, and 17 significant digits round-trip a double.
  for (int j = 0; j < 2; ++j) {
    for (long k = 0; k < log.samples(); ++k) {
      ASSERT_EQ(log.q[j][k], simulated.run.true_position[j][k]) << j << " " << k;
      ASSERT_EQ(log.qdot[j][k], simulated.run.true_velocity[j][k]) << j << " " << k;
      ASSERT_EQ(log.u[j][k], simulated.run.log.u[j][k]) << j << " " << k;
    }
  }
}

TEST(SimulatedLog, TheSeedIsTheFirstReplicatesAndOutliersLeaveTheSensorsDrawsAlone) {
  nlohmann::json scenario = *built_in_log_scenario("pendulum");
  scenario["sampling"]["duration"] = 0.5;
  scenario["measurement"] = {{"noise", {{"kind", "gaussian"}, {"std", 1e-3}}}};
  const SimulatedLog a = simulate_log(scenario, "p", {});
  EXPECT_EQ(a.header["seed"], replicate_seed(1, 0));
  SimulatedLogOptions outliers;
  outliers.outlier_fraction = 0.1;
  outliers.outlier_size = 0.5;
  const SimulatedLog b = simulate_log(scenario, "p", outliers);
  SimulatedLogOptions other_seed;
  other_seed.seed = 99;
  const SimulatedLog c = simulate_log(scenario, "p", other_seed);
  long spikes = 0, same_as_other_seed = 0;
  for (long k = 0; k < a.run.log.samples(); ++k) {
    const double d = b.run.log.q[0][k] - a.run.log.q[0][k];
    // Either the same sample, or the same sample plus one spike (to rounding of y + s − s).
    EXPECT_TRUE(d == 0.0 || std::abs(d - 0.5) < 1e-12) << k << ": " << d;
    spikes += d != 0.0 ? 1 : 0;
    same_as_other_seed += a.run.log.q[0][k] == c.run.log.q[0][k] ? 1 : 0;
  }
  // 10 % of 501 samples: 50, binomial sd 6.7; ±5 sd.
  EXPECT_GT(spikes, 16);
  EXPECT_LT(spikes, 84);
  EXPECT_EQ(same_as_other_seed, 0);  // continuous noise: equal with probability 0
}

TEST(SimulatedLog, RefusesASweepAndEstimateFeedbackAtTheirPaths) {
  nlohmann::json swept = *built_in_log_scenario("pendulum");
  swept["sweep"] = {{"sampling.delta", {1e-3, 2e-3}}};
  try {
    simulate_log(swept, "s.json", {});
    ADD_FAILURE() << "a sweep was simulated";
  } catch (const JsonInputError& e) {
    EXPECT_EQ(e.path(), "s.json: $.sweep");
  }
  nlohmann::json feedback = *built_in_log_scenario("pendulum");
  feedback["controller"] = {{"type", "twisting"}, {"feedback", "estimate"}};
  try {
    simulate_log(feedback, "s.json", {});
    ADD_FAILURE() << "estimate feedback was simulated";
  } catch (const JsonInputError& e) {
    EXPECT_EQ(e.path(), "s.json: $.controller.feedback");
  }
}

}  // namespace
}  // namespace stobench
