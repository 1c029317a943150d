#include "stobench/estimators/levant_differentiator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace stobench {
namespace {

struct MaxErrors {
  double position = 0.0, velocity = 0.0;
};

/// Differentiates y = sin t + noise_amplitude sin(noise_omega t) (L = 1 bounds |d²/dt² sin t|),
/// returning the max errors against (sin t, cos t) over [10, 20] s, after convergence.
MaxErrors run_on_sine(double delta, double noise_amplitude = 0.0, double noise_omega = 0.0) {
  LevantDifferentiator<1> d(Vec<1>(1.0), delta);
  d.reset({});
  MaxErrors m;
  const long steps = std::lround(20.0 / delta);
  for (long k = 0; k <= steps; ++k) {
    const double t = k * delta;
    const double y = std::sin(t) + noise_amplitude * std::sin(noise_omega * t);
    const Estimate<1> x = d.step({t, Vec<1>(y), Vec<1>(0.0)});
    if (t >= 10.0) {
      m.position = std::max(m.position, std::abs(std::sin(t) - x.q[0]));
      m.velocity = std::max(m.velocity, std::abs(std::cos(t) - x.qdot[0]));
    }
  }
  return m;
}

TEST(LevantDifferentiator, AccuracyScalesLikeDeltaSquaredAndDelta) {
  // Levant (1998), Theorem 2 of the paper: |e0| <= μ0 δ², |e1| <= μ1 δ. Over a decade of δ the
  // measured log-log slopes must be 2 and 1 within 0.25 (max errors of a chattering signal are
  // sampled, so the slopes are not exact).
  const MaxErrors coarse = run_on_sine(1e-3), fine = run_on_sine(1e-4);
  EXPECT_NEAR(std::log10(coarse.position / fine.position), 2.0, 0.25);
  EXPECT_NEAR(std::log10(coarse.velocity / fine.velocity), 1.0, 0.25);
}

TEST(LevantDifferentiator, NoiseErrorScalesLikeTheSquareRootOfTheNoise) {
  // Bounded noise ε sin(ωt): the derivative error is O(sqrt(ε)) (Levant 1998, Theorem 2), so 4×
  // the noise gives about 2× the error. δ = 1e-5 keeps the sampling error (~μ1 δ) two decades
  // below the noise's; the band [1.6, 2.5] allows for the constant of the bound not being
  // exactly reached by a sinusoid.
  const double delta = 1e-5, omega = 300.0;
  const MaxErrors small = run_on_sine(delta, 1e-4, omega), large = run_on_sine(delta, 4e-4, omega);
  const double ratio = large.velocity / small.velocity;
  EXPECT_GT(ratio, 1.6);
  EXPECT_LT(ratio, 2.5);
}

TEST(LevantDifferentiator, GainsFollowLevantsRule) {
  const LevantDifferentiator<1> d(Vec<1>(4.0), 1e-3);
  EXPECT_DOUBLE_EQ(d.params()["alpha"][0].get<double>(), 1.1 * 4.0);
  EXPECT_DOUBLE_EQ(d.params()["lambda"][0].get<double>(), 1.5 * 2.0);
  EXPECT_THROW(LevantDifferentiator<1>(Vec<1>(0.0), 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
