#include "stobench/plants/truth_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "stobench/plants/mass_spring.h"
#include "stobench/plants/pendulum.h"

namespace stobench {
namespace {

MassSpring coulomb_block(double mass, double coulomb, double viscous = 0.0, double stiffness = 0.0) {
  return MassSpring{.mass = mass, .stiffness = stiffness, .joint_friction = {.coulomb = coulomb, .viscous = viscous}};
}

/// Runs the simulator for duration with input u held, in steps of dt.
template <class Plant>
void run_for(TruthSimulator<Plant>& sim, double duration, double dt, double u) {
  const long steps = std::lround(duration / dt);
  for (long k = 0; k < steps; ++k) sim.advance(dt, Vec<1>(u));
}

TEST(StickSlip, BlockUnderForceBelowStaticLevelStaysExactlyAtRest) {
  TruthSimulator<MassSpring> sim(coulomb_block(2.0, 1.0), {});
  sim.reset(0.0, Vec<1>(0.3), Vec<1>(0.0));
  run_for(sim, 1.0, 1e-3, 0.8);  // |u| = 0.8 < Fc = 1
  EXPECT_EQ(sim.q()[0], 0.3);
  EXPECT_EQ(sim.qdot()[0], 0.0);
  EXPECT_EQ(sim.mode(0), JointMode::kStuck);
  EXPECT_EQ(sim.events(), 0);
}

TEST(StickSlip, BlockUnderForceAboveStaticLevelSlidesWithAnalyticAcceleration) {
  // a = (u − Fc) / m = (3 − 1) / 2 = 1: q(t) = q0 + t²/2, which RK4 integrates exactly; the
  // tolerance 1e-10 is the rounding of 1e5 substeps.
  TruthSimulator<MassSpring> sim(coulomb_block(2.0, 1.0), {});
  sim.reset(0.0, Vec<1>(0.0), Vec<1>(0.0));
  run_for(sim, 1.0, 1e-3, 3.0);
  EXPECT_NEAR(sim.q()[0], 0.5, 1e-10);
  EXPECT_NEAR(sim.qdot()[0], 1.0, 1e-10);
  EXPECT_NEAR(sim.acceleration(Vec<1>(3.0))[0], 1.0, 1e-15);
  EXPECT_EQ(sim.mode(0), JointMode::kSlidingPositive);
}

TEST(StickSlip, ViscousCoulombBlockStopsAtTheAnalyticTimeAndStays) {
  // m v' = −Fc − b v: v(t) = (v0 + Fc/b) e^{−b t/m} − Fc/b, stopping at t* = (m/b) ln(1 + b v0 / Fc),
  // at q* = (m/b) (v0 − (Fc/b) ln(1 + b v0/Fc)). Tolerance 1e-9: RK4 at h = 1e-5 and event bisection.
  const double m = 1.5, fc = 1.0, b = 0.5, v0 = 2.0;
  const double t_stop = (m / b) * std::log(1.0 + b * v0 / fc);
  const double q_stop = (m / b) * (v0 - (fc / b) * std::log(1.0 + b * v0 / fc));
  TruthSimulator<MassSpring> sim(coulomb_block(m, fc, b), {});
  sim.reset(0.0, Vec<1>(0.0), Vec<1>(v0));
  const double dt = 1e-3;
  double max_speed_after_stop = 0.0;
  for (long k = 0; k < 4000; ++k) {
    sim.advance(dt, Vec<1>(0.0));
    const double t = (k + 1) * dt;
    if (t < t_stop - dt) {
      const double v_exact = (v0 + fc / b) * std::exp(-b * t / m) - fc / b;
      EXPECT_NEAR(sim.qdot()[0], v_exact, 1e-9) << t;
    } else if (t > t_stop + dt) {
      max_speed_after_stop = std::max(max_speed_after_stop, std::abs(sim.qdot()[0]));
    }
  }
  EXPECT_NEAR(sim.q()[0], q_stop, 1e-9);
  EXPECT_EQ(max_speed_after_stop, 0.0);  // no chattering around zero velocity
  EXPECT_EQ(sim.events(), 1);
}

TEST(StickSlip, CoulombOscillatorLosesTwoFcOverKPerHalfCycleThenSticks) {
  // m = k = 1, Fc = 0.1, x0 = 1: each half cycle lasts π and ends 2 Fc / k closer to 0, so the
  // turning points are −0.8, 0.6, −0.4, 0.2, then 0.0 at t = 5π, where the spring force 0 is
  // within Fc and the block stays for good. Tolerance 1e-8: RK4 at h = 1e-5 plus event location.
  TruthSimulator<MassSpring> sim(coulomb_block(1.0, 0.1, 0.0, 1.0), {});
  sim.reset(0.0, Vec<1>(1.0), Vec<1>(0.0));
  const double dt = 1e-3;
  double t = 0.0;
  const double expected_turning[] = {-0.8, 0.6, -0.4, 0.2, 0.0};
  for (int half_cycle = 0; half_cycle < 5; ++half_cycle) {
    const double t_turn = (half_cycle + 1) * std::numbers::pi;
    while (t + dt < t_turn) {
      sim.advance(dt, Vec<1>(0.0));
      t += dt;
    }
    sim.advance(t_turn - t, Vec<1>(0.0));
    t = t_turn;
    EXPECT_NEAR(sim.q()[0], expected_turning[half_cycle], 1e-8) << "half cycle " << half_cycle;
    EXPECT_NEAR(sim.qdot()[0], 0.0, 1e-8) << "half cycle " << half_cycle;
  }
  EXPECT_EQ(sim.events(), 10);  // break-away at t = 0, four reversals (stop + release), final stop
  run_for(sim, 2.0, dt, 0.0);
  EXPECT_NEAR(sim.q()[0], 0.0, 1e-8);
  EXPECT_EQ(sim.qdot()[0], 0.0);
  EXPECT_EQ(sim.mode(0), JointMode::kStuck);
}

TEST(TruthIntegrator, FrictionFreePendulumConservesEnergy) {
  // Energy drift bound 1e-10 relative over 10 s: RK4's local error at h = 1e-5 is ~h⁵ |x⁽⁵⁾|.
  Pendulum p = Pendulum::paper();
  p.joint_friction = {};
  TruthSimulator<Pendulum> sim(p, {});
  sim.reset(0.0, Vec<1>(1.0), Vec<1>(0.0));
  const auto energy = [&] {
    return 0.5 * p.inertia * sim.qdot()[0] * sim.qdot()[0] +
           0.5 * p.mass * p.gravity * p.length * (1 - std::cos(sim.q()[0]));
  };
  const double e0 = energy();
  double max_drift = 0.0;
  for (int k = 0; k < 10000; ++k) {
    sim.advance(1e-3, Vec<1>(0.0));
    max_drift = std::max(max_drift, std::abs(energy() - e0) / e0);
  }
  EXPECT_LT(max_drift, 1e-10);
  EXPECT_GT(sim.events(), 10);  // the turning points were crossed as events, and released at once
}

TEST(TruthIntegrator, LinearOscillatorMatchesAnalyticSolution) {
  // m = 1, k = 4: x(t) = cos 2t + 0.25 sin 2t for x0 = 1, v0 = 0.5. Bound 1e-10 over 10 s.
  TruthSimulator<MassSpring> sim(MassSpring{.mass = 1.0, .stiffness = 4.0}, {});
  sim.reset(0.0, Vec<1>(1.0), Vec<1>(0.5));
  double max_error = 0.0;
  for (int k = 1; k <= 10000; ++k) {
    sim.advance(1e-3, Vec<1>(0.0));
    const double t = k * 1e-3;
    max_error = std::max(max_error, std::abs(sim.q()[0] - (std::cos(2 * t) + 0.25 * std::sin(2 * t))));
  }
  EXPECT_LT(max_error, 1e-10);
}

TEST(TruthIntegrator, RejectsBadOptions) {
  EXPECT_THROW(TruthSimulator<MassSpring>(MassSpring{}, {.max_substep = 0.0}), std::invalid_argument);
  EXPECT_THROW(TruthSimulator<MassSpring>(MassSpring{}, {.min_substeps = 0}), std::invalid_argument);
  TruthSimulator<MassSpring> sim(MassSpring{}, {});
  sim.reset(0.0, Vec<1>(0.0), Vec<1>(0.0));
  EXPECT_THROW(sim.advance(-1e-3, Vec<1>(0.0)), std::invalid_argument);
}

TEST(TruthSimulator, AMaxSubstepAskingForMoreThanItsCapIsRefusedNotTruncated) {
  // 1e-3 s in steps of 1e-15 s is 1e12 substeps: as an int it would wrap to a coarse truth.
  for (const double max_substep : {1e-15, 1e-11}) {
    TruthSimulator<MassSpring> sim(MassSpring{}, {.max_substep = max_substep});
    sim.reset(0.0, Vec<1>(0.1), Vec<1>(0.0));
    try {
      sim.advance(1e-3, Vec<1>(0.0));
      ADD_FAILURE() << max_substep << " was integrated";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("more than 1e7; increase max_substep"), std::string::npos) << e.what();
    }
  }
  // Below the cap it integrates (1e-3 s in steps of 1e-9 s: 1e6 substeps).
  TruthSimulator<MassSpring> fine(MassSpring{}, {.max_substep = 1e-9});
  fine.reset(0.0, Vec<1>(0.1), Vec<1>(0.0));
  EXPECT_NO_THROW(fine.advance(1e-3, Vec<1>(0.0)));
}

}  // namespace
}  // namespace stobench
