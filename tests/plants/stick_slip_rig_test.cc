#include "stobench/plants/stick_slip_rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "stobench/plants/nominal_model.h"
#include "stobench/plants/truth_simulator.h"

namespace stobench {
namespace {

TEST(StickSlipRig, StickAndSlipPhasesAndPeriodMatchTheAnalyticLimitCycle) {
  // m = k = 1 (ω = 1), v_d = 1, Fc = 1, Fs = 1.5, starting at rest with a slack spring:
  //  - first stick until the spring force v_d t reaches Fs: t = Fs / (k v_d) = 1.5 s;
  //  - each slip is m s̈ = −k s + Fc for the spring extension s, from s = Fs/k, ṡ = v_d, until the
  //    block's velocity v_d − ṡ is zero again: θ = ω t_slip = 2π − 2 atan(ω (Fs − Fc) / (k v_d)),
  //    ending at s = (2 Fc − Fs) / k, which friction holds;
  //  - each later stick reloads s to Fs/k: 2 (Fs − Fc) / (k v_d) = 1 s.
  // Phases are read at the 1e-4 s output steps, so each duration is within 2e-4 s, and the spring
  // force read at the first output after a stop is 2 Fc − Fs plus at most the loading k v_d dt
  // since the stop.
  const StickSlipRig rig{.mass = 1.0, .stiffness = 1.0, .drive_velocity = 1.0};
  const double fc = 1.0, fs = 1.5;
  const double slip = (2.0 * std::numbers::pi - 2.0 * std::atan((fs - fc) / 1.0)) / 1.0;
  const double stick = 2.0 * (fs - fc) / 1.0;
  TruthSimulator<StickSlipRig> sim(rig, {});
  sim.reset(0.0, Vec<1>(0.0), Vec<1>(0.0));
  const double dt = 1e-4;
  std::vector<double> changes;  // the times at which the mode changes between stuck and sliding
  std::vector<double> spring_at_stop;
  bool stuck = true;
  for (long k = 1; k <= 150000; ++k) {
    sim.advance(dt, Vec<1>(0.0));
    const bool now_stuck = sim.mode(0) == JointMode::kStuck;
    if (now_stuck != stuck) {
      changes.push_back(k * dt);
      if (now_stuck) spring_at_stop.push_back(rig.stiffness * (rig.drive_velocity * k * dt - sim.q()[0]));
      stuck = now_stuck;
    }
    EXPECT_GE(sim.qdot()[0], 0.0);  // the block never moves backwards
  }
  ASSERT_GE(changes.size(), 5u);
  EXPECT_NEAR(changes[0], fs / 1.0, 2e-4);
  for (std::size_t i = 1; i + 1 < changes.size(); ++i) {
    const bool slipping = i % 2 == 1;
    EXPECT_NEAR(changes[i] - changes[i - 1], slipping ? slip : stick, 2e-4) << i;
  }
  const double period = changes[3] - changes[1];
  EXPECT_NEAR(period, stick + slip, 2e-4);
  for (double f : spring_at_stop) {
    EXPECT_GE(f, 2 * fc - fs - 1e-9);  // 1e-9: event bisection and RK4 rounding
    EXPECT_LE(f, 2 * fc - fs + rig.stiffness * rig.drive_velocity * dt);
  }
}

TEST(StickSlipRig, NominalModelKnowsTheDrive) {
  // The drive d(t) = k (s0 + v_d t) is a known input: the nominal acceleration at rest with a
  // stretched spring is (k (s0 + v_d t) − k q − viscous) / m.
  const StickSlipRig rig{.mass = 2.0, .stiffness = 3.0, .drive_velocity = 0.5, .drive_start = 0.1};
  const PlantNominalModel<StickSlipRig> model(rig, {});
  const double t = 2.0, q = 0.3;
  EXPECT_DOUBLE_EQ(model.acceleration(t, Vec<1>(q), Vec<1>(0.0), Vec<1>(0.0))[0], 3.0 * (0.1 + 0.5 * t - q) / 2.0);
}

}  // namespace
}  // namespace stobench
