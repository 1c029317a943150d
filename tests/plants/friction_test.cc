// Friction laws in the truth simulator: Stribeck and LuGre steady states, LuGre pre-sliding and
// the choice of the stiff LuGre integration.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "stobench/plants/lugre_friction.h"
#include "stobench/plants/mass_spring.h"
#include "stobench/plants/stribeck_friction.h"
#include "stobench/plants/truth_simulator.h"

namespace stobench {
namespace {

/// The Canudas de Wit et al. (1995) Stribeck curve, written out independently of the code:
/// Fc + (Fs − Fc) exp(−(v/vs)²) + σ2 v for v > 0.
double canudas_steady_state(double v) { return 1.0 + 0.5 * std::exp(-(v / 0.001) * (v / 0.001)) + 0.4 * v; }

/// Runs a block under a constant force until it slides at its terminal velocity.
template <class Friction>
TruthSimulator<BasicMassSpring<Friction>> slide(const Friction& law, double mass, double force, double v0,
                                                double duration, TruthIntegratorOptions options = {}) {
  TruthSimulator<BasicMassSpring<Friction>> sim(BasicMassSpring<Friction>{.mass = mass, .joint_friction = law},
                                                options);
  sim.reset(0.0, Vec<1>(0.0), Vec<1>(v0));
  const long steps = std::lround(duration / 1e-3);
  for (long k = 0; k < steps; ++k) sim.advance(1e-3, Vec<1>(force));
  return sim;
}

// The sweep stays where the steady-state curve rises (dF/dv = g'(v) + σ2 > 0, v >= 4 vs); on the
// falling branch steady sliding under a constant force is unstable.
const double kSweep[] = {0.005, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0};

TEST(Stribeck, BlockSettlesAtTheVelocityWhereTheLawEqualsTheForce) {
  // m = 0.01: the velocity relaxes with time constant m / (dF/dv) <= 0.025 s, so 1 s is > 40 time
  // constants and the remaining transient is < e^-40. Tolerance 1e-9 N: RK4 rounding.
  for (const double v : kSweep) {
    const double force = canudas_steady_state(v);
    const auto sim = slide(StribeckFriction{}, 0.01, force, 1.2 * v, 1.0);
    EXPECT_NEAR(sim.qdot()[0], v, 1e-9 / 0.4) << v;
    EXPECT_NEAR(sim.friction_force()[0], force, 1e-9) << v;
  }
}

TEST(LuGre, SteadyStateFrictionIsTheStribeckCurvePlusViscous) {
  // The LuGre steady state at constant v is g(v) + σ2 v (Canudas de Wit et al. 1995, Section 2).
  // Same time constants as above, plus the bristle's σ0 v / g(v) >= 300 /s. Tolerance 1e-8 N:
  // the RK4 error on the bristle at h σ0 |v| / g <= 0.5.
  const LuGreFriction law;
  for (const double v : kSweep) {
    const double force = canudas_steady_state(v);
    const auto sim = slide(law, 0.01, force, 1.2 * v, 1.0);
    EXPECT_NEAR(sim.qdot()[0], v, 1e-8 / 0.4) << v;
    EXPECT_NEAR(sim.friction_force()[0], force, 1e-8) << v;
    EXPECT_NEAR(sim.friction_state()[0], law.steady_state_deflection(v), 1e-12) << v;
  }
}

TEST(LuGre, PreSlidingDisplacementIsSpringLikeWithStiffnessSigma0) {
  // Under a small force F << Fc the body creeps to x with σ0 z = F, and z = x to first order in
  // F / Fs: along the loading curve z = (Fs/σ0)(1 − exp(−σ0 x / Fs)), so F / x = σ0 (1 − F/(2 Fs))
  // + O(F²). Tolerance: 3 F / (2 Fs) covers that nonlinearity and the overshoot of the damped
  // (ζ = σ1 / (2 √(σ0 m)) = 0.5) settling.
  const LuGreFriction law;
  for (const double force : {0.005, 0.01, 0.02}) {
    const auto sim = slide(law, 1.0, force, 0.0, 0.3);
    const double stiffness = force / sim.q()[0];
    EXPECT_NEAR(stiffness / law.bristle_stiffness, 1.0, 1.5 * force / 1.5) << force;
    EXPECT_LT(std::abs(sim.qdot()[0]), 1e-9) << force;  // at rest: it has stuck, not slid
  }
}

TEST(LuGre, TruthIntegrationMatchesATenTimesFinerRun) {
  // A LuGre block driven into breakaway, slip at up to ~2 m/s and back to rest: the default
  // options against max_substep and stiff_step_limit both divided by 10. RK4 is fourth order, so
  // the default's error is ~1e4 times the finer run's; 1e-9 m and 1e-7 m/s bound it here.
  const LuGreFriction law;
  const auto run = [&](TruthIntegratorOptions options) {
    using Block = BasicMassSpring<LuGreFriction>;
    TruthSimulator<Block> sim(Block{.mass = 1.0, .stiffness = 2.0, .joint_friction = law}, options);
    sim.reset(0.0, Vec<1>(0.0), Vec<1>(0.0));
    for (int k = 0; k < 1000; ++k) sim.advance(1e-3, Vec<1>(k < 500 ? 4.0 : 0.0));
    return sim;
  };
  const auto coarse = run({});
  const auto fine = run({.max_substep = 1e-6, .stiff_step_limit = 0.05});
  EXPECT_NEAR(coarse.q()[0], fine.q()[0], 1e-9);
  EXPECT_NEAR(coarse.qdot()[0], fine.qdot()[0], 1e-7);
  EXPECT_NEAR(coarse.friction_state()[0], fine.friction_state()[0], 1e-12);
  EXPECT_GT(std::abs(fine.q()[0]), 0.1);  // it really slid
}

TEST(Friction, BadParametersAreRejectedByName) {
  const auto message = [](const auto& law) {
    try {
      law.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  using ::testing::HasSubstr;
  EXPECT_THAT(message(LuGreFriction{.bristle_stiffness = 0.0}), HasSubstr("friction.bristle_stiffness"));
  EXPECT_THAT(message(LuGreFriction{.bristle_damping = -1.0}), HasSubstr("friction.bristle_damping"));
  EXPECT_THAT(message(StribeckFriction{.coulomb = 2.0, .static_friction = 1.0}), HasSubstr("friction.static_friction"));
  EXPECT_THAT(message(CoulombViscousFriction{.static_friction = -1.0}), HasSubstr("friction.static_friction"));
  EXPECT_EQ(message(LuGreFriction{}), "no throw");
  EXPECT_EQ(LuGreFriction{}.describe()["law"], "lugre");
}

}  // namespace
}  // namespace stobench
