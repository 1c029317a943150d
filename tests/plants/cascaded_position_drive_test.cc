// The EMPS benchmark's cascaded drive (plants/cascaded_position_drive.h) step by step against values
// worked out by hand from eq. 6–7, its saturation, and closed around a joint (plants/drive_replay.h):
// the analytic steady state under a constant offset and an injected voltage.

#include "stobench/plants/cascaded_position_drive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/drive_replay.h"
#include "stobench/plants/friction_joint.h"

namespace stobench {
namespace {

// Round numbers, so that each output can be worked out by hand.
const CascadedPositionDrive kSmallDrive{
    .position_gain = 2.0, .velocity_gain = 3.0, .force_per_volt = 5.0, .voltage_limit = 100.0, .period = 0.1};

// The EMPS drive (the benchmark's kp, kv, gtau and 10 V) at 1 kHz.
const CascadedPositionDrive kEmpsDrive{.position_gain = 160.18,
                                       .velocity_gain = 243.45,
                                       .force_per_volt = 35.15065188,
                                       .voltage_limit = 10.0,
                                       .period = 1e-3};

// Rounding of a handful of operations on numbers of order 1.
constexpr double kRounding = 1e-12;

TEST(CascadedPositionDrive, StepsAsTheBenchmarksEquations) {
  CascadedPositionDriveLoop loop(kSmallDrive);
  loop.reset(1.0, 0.0);  // at rest at q = 1
  // k = 0: q_fm = q_fm(-1) = 1, no velocity: vir = kp kv (2 - 1) = 6.
  EXPECT_NEAR(loop.step(2.0, 1.0), 6.0, kRounding);
  EXPECT_NEAR(loop.velocity(), 0.0, kRounding);
  // k = 1: q_fm = 0.5 (1.2) + 0.5 (1) = 1.1, q̇_m = (1.1 - 1) / 0.1 = 1: vir = 6 (2 - 1.2) - 3 (1) = 1.8.
  EXPECT_NEAR(loop.step(2.0, 1.2), 1.8, kRounding);
  EXPECT_NEAR(loop.velocity(), 1.0, kRounding);
  // k = 2: q_fm = 1.3, q̇_m = 2 (the ramp's slope): vir = 6 (0.6) - 3 (2) = -2.4; injected 0.5 V on top.
  EXPECT_NEAR(loop.step(2.0, 1.4, 0.5), -1.9, kRounding);
  EXPECT_NEAR(loop.velocity(), 2.0, kRounding);
  EXPECT_NEAR(loop.force(-1.9), -9.5, kRounding);
}

TEST(CascadedPositionDrive, ResetAtAVelocityContinuesTheRamp) {
  CascadedPositionDriveLoop loop(kSmallDrive);
  loop.reset(1.0, 2.0);  // moving at 2 through q = 1
  for (int k = 0; k < 3; ++k) {
    loop.step(0.0, 1.0 + 0.2 * k);
    EXPECT_NEAR(loop.velocity(), 2.0, kRounding) << "sample " << k;
  }
}

TEST(CascadedPositionDrive, SaturatesAtItsLimit) {
  CascadedPositionDriveLoop loop(kSmallDrive);
  loop.reset(0.0, 0.0);
  EXPECT_EQ(loop.step(1000.0, 0.0), 100.0);
  loop.reset(0.0, 0.0);
  EXPECT_EQ(loop.step(-1000.0, 0.0, 50.0), -100.0);
  // Closed around the EMPS joint, a 10 cm step of the reference saturates the drive at first: the
  // force is gtau 10 V exactly, then comes off the limit.
  const FrictionJoint<CoulombViscousFriction> joint{
      .inertia = 95.0, .offset = 0.0, .joint_friction = {.coulomb = 20.0, .viscous = 200.0}};
  const std::vector<double> reference(300, 0.1);
  const SampledRun<1> run = replay_drive(joint, kEmpsDrive, reference, {}, Estimate<1>{});
  EXPECT_EQ(run.samples.front().u[0], 10.0 * kEmpsDrive.force_per_volt);
  EXPECT_LT(run.samples.back().u[0], 10.0 * kEmpsDrive.force_per_volt);
  for (const auto& s : run.samples) EXPECT_LE(std::abs(s.u[0]), 10.0 * kEmpsDrive.force_per_volt);
}

TEST(CascadedPositionDrive, SettlesWhereTheOffsetAndTheInjectionBalanceThePositionLoop) {
  // Without Coulomb friction the loop settles at rest where gtau (kp kv (qg − q) + w) = c:
  //   q = qg + (gtau w − c) / (gtau kp kv).
  // Its poles: M s² + (Fv + gtau kv) s + gtau kv kp = 0, ωn = 120 rad/s and ζ = 0.38 here, so after
  // 1.5 s the transient is below e^{-46 · 1.5} of the 0.1 mm step (small enough not to saturate the
  // drive, 3.9 V): what is left is rounding.
  const double offset = -3.2, injected = 0.02;
  const FrictionJoint<CoulombViscousFriction> joint{
      .inertia = 95.0, .offset = offset, .joint_friction = {.coulomb = 0.0, .viscous = 200.0}};
  const std::vector<double> reference(1501, 1e-4);
  ASSERT_LT(kEmpsDrive.position_gain * kEmpsDrive.velocity_gain * reference[0], kEmpsDrive.voltage_limit);
  const SampledRun<1> run =
      replay_drive(joint, kEmpsDrive, reference, std::vector<double>(reference.size(), injected), Estimate<1>{});
  const double g = kEmpsDrive.force_per_volt;
  const double expected = 1e-4 + (g * injected - offset) / (g * kEmpsDrive.position_gain * kEmpsDrive.velocity_gain);
  EXPECT_NEAR(run.truth.back().q[0], expected, 1e-15);  // the offset alone moves it by 2.3e-6 m
  EXPECT_NEAR(run.truth.back().qdot[0], 0.0, 1e-12);
}

}  // namespace
}  // namespace stobench
