#include "stobench/estimators/kalman_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "stobench/plants/random.h"

namespace stobench {
namespace {

::testing::AssertionResult near(const Mat<2>& a, const Mat<2>& b, double relative) {
  if ((a - b).norm() <= relative * b.norm()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\n"
                                       << a << "\nvs\n"
                                       << b << "\nrelative difference " << (a - b).norm() / b.norm();
}

TEST(KalmanFilter, DoublingSolvesTheRiccatiEquation) {
  // Against the plain Riccati recursion iterated to its fixed point (a different algorithm) and
  // the equation's residual; 1e-12 relative is rounding over the iterations.
  for (double delta : {1e-2, 1e-3}) {
    using Kf = KalmanFilter<1, 2>;
    const double q = 2.0, r = 1e-3;
    const Kf kf({Vec<1>(q), Vec<1>(r)}, delta);
    const Mat<2> f = Kf::transition_matrix(delta), qd = Kf::process_noise(q, delta);
    Mat<2> p = qd;
    for (int k = 0; k < 200000; ++k) {
      const Eigen::Vector2d gain = p.col(0) / (p(0, 0) + r);
      p = f * (p - gain * p.row(0)) * f.transpose() + qd;
    }
    EXPECT_TRUE(near(kf.prior_covariance(0), p, 1e-12)) << "delta " << delta;
    const Mat<2>& x = kf.prior_covariance(0);
    const Mat<2> residual = f * (x - x.col(0) * x.row(0) / (x(0, 0) + r)) * f.transpose() + qd - x;
    EXPECT_LT(residual.norm(), 1e-12 * x.norm());
  }
}

TEST(KalmanFilter, ProcessNoiseIsTheExactDiscretization) {
  // Bar-Shalom et al. (6.2.2-12) for constant velocity and (6.2.3-8) for constant acceleration.
  const double q = 3.0, d = 0.1;
  const Mat<2> cv = KalmanFilter<1, 2>::process_noise(q, d);
  EXPECT_DOUBLE_EQ(cv(0, 0), q * d * d * d / 3.0);
  EXPECT_DOUBLE_EQ(cv(0, 1), q * d * d / 2.0);
  EXPECT_DOUBLE_EQ(cv(1, 1), q * d);
  const Mat<3> ca = KalmanFilter<1, 3>::process_noise(q, d);
  EXPECT_DOUBLE_EQ(ca(0, 0), q * std::pow(d, 5) / 20.0);
  EXPECT_DOUBLE_EQ(ca(0, 1), q * std::pow(d, 4) / 8.0);
  EXPECT_DOUBLE_EQ(ca(0, 2), q * std::pow(d, 3) / 6.0);
  EXPECT_DOUBLE_EQ(ca(1, 1), q * std::pow(d, 3) / 3.0);
  EXPECT_DOUBLE_EQ(ca(2, 2), q * d);
}

TEST(KalmanFilter, SteadyStateCovarianceMatchesTheErrorsOnAConstantVelocityTruth) {
  // Truth: the constant-velocity model itself, x_{k+1} = F x_k + w_k, w ~ N(0, Q), y = q + v,
  // v ~ N(0, r). The sample covariance of the filter's posterior error over 1e6 steps must equal
  // the steady-state posterior covariance from the Riccati solution. The filter's bandwidth is
  // (q/(r δ))^{1/4} ≈ 32 rad/s, so errors decorrelate within ~10 steps: ≈ 1e5 effective samples,
  // a variance estimate with σ ≈ sqrt(2/1e5) ≈ 0.45 %; the band of 3 % is ~6σ.
  const double delta = 1e-2, q = 1.0, r = 1e-4;
  KalmanFilter<1, 2> kf({Vec<1>(q), Vec<1>(r)}, delta);
  const Mat<2> f = KalmanFilter<1, 2>::transition_matrix(delta);
  const Mat<2> chol = KalmanFilter<1, 2>::process_noise(q, delta).llt().matrixL();
  Rng rng(20260314);
  Eigen::Vector2d x(0.0, 1.0);
  kf.reset({Vec<1>(0.0), Vec<1>(1.0)});
  Mat<2> sum = Mat<2>::Zero();
  const int kBurnIn = 1000, kSteps = 1000000;
  for (int k = 0; k < kBurnIn + kSteps; ++k) {
    const double y = x[0] + std::sqrt(r) * rng.standard_normal();
    const Estimate<1> e = kf.step({k * delta, Vec<1>(y), Vec<1>(0.0)});
    const Eigen::Vector2d error(x[0] - e.q[0], x[1] - e.qdot[0]);
    if (k >= kBurnIn) sum += error * error.transpose();
    x = f * x + chol * Eigen::Vector2d(rng.standard_normal(), rng.standard_normal());
  }
  const Mat<2> sample = sum / kSteps;
  const Mat<2>& expected = kf.posterior_covariance(0);
  EXPECT_NEAR(sample(0, 0) / expected(0, 0), 1.0, 0.03);
  EXPECT_NEAR(sample(1, 1) / expected(1, 1), 1.0, 0.03);
  // The correlation coefficient, σ ≈ 1/sqrt(1e5) ≈ 3e-3; band 0.02.
  const double rho = sample(0, 1) / std::sqrt(sample(0, 0) * sample(1, 1));
  const double rho_expected = expected(0, 1) / std::sqrt(expected(0, 0) * expected(1, 1));
  EXPECT_NEAR(rho, rho_expected, 0.02);
}

TEST(KalmanFilter, TracksAConstantAccelerationWithoutBias) {
  // The constant-acceleration model follows q = t² exactly once converged (noise-free), where
  // the constant-velocity one lags: its velocity error tends to a nonzero constant.
  const double delta = 1e-3;
  KalmanFilter<1, 3> ca({Vec<1>(1e3), Vec<1>(1e-6)}, delta);
  KalmanFilter<1, 2> cv({Vec<1>(1e3), Vec<1>(1e-6)}, delta);
  ca.reset({});
  cv.reset({});
  Estimate<1> eca, ecv;
  for (int k = 0; k <= 5000; ++k) {
    const double t = k * delta;
    eca = ca.step({t, Vec<1>(t * t), Vec<1>(0.0)});
    ecv = cv.step({t, Vec<1>(t * t), Vec<1>(0.0)});
  }
  EXPECT_NEAR(eca.qdot[0], 2.0 * 5.0, 1e-9);  // rounding only: the model is exact for t²
  EXPECT_GT(std::abs(ecv.qdot[0] - 10.0), 1e-4);
}

}  // namespace
}  // namespace stobench
