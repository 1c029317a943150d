// estimators/portable_trig.h against long double's sinl and cosl (64-bit significand: 11 bits more
// than a double, so the reference's own error is about 2^-11 ulp of the double result).

#include "stobench/estimators/portable_trig.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "stobench/estimators/dual_number.h"
#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/friction_joint.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/two_link_arm.h"

namespace stobench {
namespace {

/// The header's bound, over [−kPortableTrigExactRange, kPortableTrigExactRange].
constexpr double kMaxUlps = 1.0;

/// |got − exact| in units of the last place of a double in exact's binade.
double ulps(double got, long double exact) {
  if (exact == 0.0L) return got == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  const double ulp = std::ldexp(1.0, std::max(ilogbl(exact), std::numeric_limits<double>::min_exponent - 1) - 52);
  return static_cast<double>(fabsl(static_cast<long double>(got) - exact) / ulp);
}

/// The largest error in ulps of portable_sin and portable_cos at x.
double worst_ulps_at(double x) {
  const long double lx = x;
  return std::max(ulps(portable_sin(x), sinl(lx)), ulps(portable_cos(x), cosl(lx)));
}

TEST(PortableTrig, WithinOneUlpOnADenseGridOfTheModelsAngles) {
  // 2^19 points over [−4π, 4π]: every quadrant several times, and the reduction's first steps.
  constexpr int kPoints = 1 << 19;
  double worst = 0.0;
  for (int i = 0; i <= kPoints; ++i)
    worst = std::max(worst, worst_ulps_at(-4 * std::numbers::pi + 8 * std::numbers::pi * i / kPoints));
  EXPECT_LE(worst, kMaxUlps);
}

TEST(PortableTrig, WithinOneUlpOverTheWholeExactRange) {
  std::mt19937_64 random(19);
  std::uniform_real_distribution<double> angle(-kPortableTrigExactRange, kPortableTrigExactRange);
  double worst = 0.0;
  for (int i = 0; i < (1 << 17); ++i) worst = std::max(worst, worst_ulps_at(angle(random)));
  EXPECT_LE(worst, kMaxUlps);
}

TEST(PortableTrig, WithinOneUlpNextToMultiplesOfHalfPi) {
  // Where r = x − k π/2 cancels most: the doubles nearest k π/2 and their neighbours, up to the
  // range's end (k ≈ 1e6); the reduction's extra bits are what keep these within the bound.
  double worst = 0.0;
  for (long k = 1; k <= 1'000'000; k += 997) {
    const double x = static_cast<double>(k * 1.570796326794896619231321691639751442L);
    for (double y : {std::nextafter(x, 0.0), x, std::nextafter(x, 2 * x)}) {
      worst = std::max({worst, worst_ulps_at(y), worst_ulps_at(-y)});
    }
  }
  EXPECT_LE(worst, kMaxUlps);
}

TEST(PortableTrig, WithinOneUlpNextToOddMultiplesOfQuarterPi) {
  // Where the quadrant changes and |r| is near π/4: the kernels' corrections are largest against
  // the result there, and the rounding of |x| 2/π to k may pick either neighbour.
  double worst = 0.0;
  for (int k = 1; k < 64; k += 2) {
    const double x = static_cast<double>(k * 0.785398163397448309615660845819875721L);
    for (int j = -1000; j <= 1000; ++j) worst = std::max(worst, worst_ulps_at(x + j * 1e-7));
  }
  EXPECT_LE(worst, kMaxUlps);
}

TEST(PortableTrig, WithinOneUlpAtTheClosestDoubleToAMultipleOfHalfPi) {
  // The double nearest 29 π/2 is 2^-60.5 from it, the closest of every k π/2 in the exact range:
  // its cosine, ±r, needs r to about 2^-115 absolute, all of the reduction's lo.
  const double x = static_cast<double>(29 * 1.570796326794896619231321691639751442L);
  ASSERT_LT(std::fabs(static_cast<double>(cosl(static_cast<long double>(x)))), 1e-18);
  EXPECT_LE(worst_ulps_at(x), kMaxUlps);
  EXPECT_LE(worst_ulps_at(-x), kMaxUlps);
}

TEST(PortableTrig, EdgeCases) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(portable_sin(0.0)), std::bit_cast<std::uint64_t>(0.0));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(portable_sin(-0.0)), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(portable_cos(0.0), 1.0);
  EXPECT_EQ(portable_cos(-0.0), 1.0);
  const double half_pi = std::numbers::pi / 2;  // the double nearest π/2: sin is 1 − 1.9e-33, which rounds to 1
  EXPECT_EQ(portable_sin(half_pi), 1.0);
  EXPECT_EQ(portable_sin(-half_pi), -1.0);
  EXPECT_LE(ulps(portable_cos(half_pi), cosl(static_cast<long double>(half_pi))), kMaxUlps);  // 6.1e-17
  EXPECT_LE(ulps(portable_cos(-half_pi), cosl(static_cast<long double>(-half_pi))), kMaxUlps);
  EXPECT_LE(worst_ulps_at(std::numeric_limits<double>::denorm_min()), kMaxUlps);
  EXPECT_EQ(portable_sin(1e-300), 1e-300);
  EXPECT_LE(worst_ulps_at(kPortableTrigExactRange), kMaxUlps);
  for (double x : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    EXPECT_TRUE(std::isnan(portable_sin(x))) << x;
    EXPECT_TRUE(std::isnan(portable_cos(x))) << x;
  }
}

TEST(PortableTrig, BeyondTheExactRangeTheErrorIsThatOfRoundingTheArgument) {
  // The header's statement up to 1e15 rad: an absolute error up to about |x| 2^-52 (measured:
  // |x| 2^-53), in [−1, 1].
  std::mt19937_64 random(20);
  for (double end : {1e7, 1e12, 1e15}) {
    std::uniform_real_distribution<double> angle(kPortableTrigExactRange, end);
    for (int i = 0; i < 1000; ++i) {
      const double x = angle(random);
      EXPECT_LE(fabsl(portable_sin(x) - sinl(static_cast<long double>(x))), x * 0x1p-52) << x;
      EXPECT_LE(fabsl(portable_cos(x) - cosl(static_cast<long double>(x))), x * 0x1p-52) << x;
      EXPECT_LE(std::fabs(portable_sin(x)), 1.0) << x;
    }
  }
}

TEST(PortableTrig, TheSameBitsOnEveryMachine) {
  // Recorded from this implementation: plain double arithmetic in a fixed order (the build's
  // -ffp-contract=off keeps the compiler from fusing it), so any machine and C library give them.
  EXPECT_EQ(std::bit_cast<std::uint64_t>(portable_sin(0.7853981633974483)), 0x3fe6a09e667f3bccu);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(portable_sin(1.0)), 0x3feaed548f090ceeu);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(portable_cos(-2.5)), 0xbfe9a2f7ef858b7du);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(portable_sin(12345.678)), 0xbfe687d5890974a5u);
}

/// An angle where the C library's sin and cos both differ from ours in the last bit, so a model
/// that calls std::sin or std::cos shows.
double angle_where_libc_differs() {
  for (double x = 0.1;; x += 1e-3) {
    if (std::sin(x) != portable_sin(x) && std::cos(x) != portable_cos(x)) return x;
  }
}

TEST(PortableTrig, TheModelsGravityAndInertiaTermsUseIt) {
  const double x = angle_where_libc_differs();
  ASSERT_LT(x, 10.0);
  const Pendulum pendulum = Pendulum::paper();
  EXPECT_EQ(pendulum.gravity_forces(Vec<1>(x))[0],
            0.5 * pendulum.mass * pendulum.gravity * pendulum.length * portable_sin(x));
  const FrictionJoint<CoulombViscousFriction> joint{.gravity = 2.0, .offset = 0.1};
  EXPECT_EQ(joint.gravity_forces(Vec<1>(x))[0], joint.gravity * portable_sin(x) + joint.offset);
  const TwoLinkArm arm{};
  const double g12 = arm.mass2 * arm.center2 * arm.gravity * portable_cos(x);
  EXPECT_EQ(arm.gravity_forces(Vec<2>(x, 0.0))[1], g12);
  EXPECT_EQ(arm.coriolis_forces(Vec<2>(0.0, x), Vec<2>(0.0, 1.0))[0],
            -arm.mass2 * arm.length1 * arm.center2 * portable_sin(x) * (2.0 * 0.0 * 1.0 + 1.0 * 1.0));
}

/// The bits of a double, so that ±0 and NaNs compare as what they are.
std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

TEST(PortableTrig, TheScalarEntryIsTheSameFunctionBitForBit) {
  // portable_sincos_scalar skips the reduction below 0.78: on both sides of that edge, over a
  // dense grid of the models' angles, at ±0, ±∞, NaN and beyond the exact range, the same bits.
  std::vector<double> xs = {0.0,
                            -0.0,
                            std::numeric_limits<double>::infinity(),
                            -std::numeric_limits<double>::infinity(),
                            std::numeric_limits<double>::quiet_NaN(),
                            1e-300,
                            std::numbers::pi / 4,
                            1e7,
                            -1e12};
  for (double edge : {0.78, -0.78}) {
    double x = edge;
    for (int i = 0; i < 64; ++i) x = std::nextafter(x, 0.0);
    for (int i = 0; i < 128; ++i, x = std::nextafter(x, 2 * edge)) xs.push_back(x);
  }
  constexpr int kPoints = 1 << 16;
  for (int i = 0; i <= kPoints; ++i) xs.push_back(-4.0 + 8.0 * i / kPoints);
  for (double x : xs) {
    const SinCos scalar = portable_sincos_scalar(x), vector = portable_sincos(x);
    ASSERT_EQ(bits(scalar.sin), bits(vector.sin)) << x;
    ASSERT_EQ(bits(scalar.cos), bits(vector.cos)) << x;
  }
}

TEST(PortableTrig, OnDualNumbersItIsTheSameSineAndTheDerivativeIsTheOtherFunction) {
  // The EKF's Jacobian and its estimate come from the models' sine on dual numbers: the same
  // bits as on doubles, at an angle where the C library's would differ.
  const double angle = angle_where_libc_differs();
  const Dual<2> x(angle, Vec<2>(1.0, -2.0));
  const Dual<2> s = sin(x), c = cos(x);
  EXPECT_EQ(s.a, portable_sin(angle));
  EXPECT_EQ(s.v[0], portable_cos(angle));
  EXPECT_EQ(s.v[1], -2.0 * portable_cos(angle));
  EXPECT_EQ(c.a, portable_cos(angle));
  EXPECT_EQ(c.v[0], -portable_sin(angle));
  EXPECT_EQ(c.v[1], 2.0 * portable_sin(angle));
  const Dual<2> through_the_template = portable_sin(x);
  EXPECT_EQ(through_the_template.a, s.a);
}

}  // namespace
}  // namespace stobench
