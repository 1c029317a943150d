#include "stobench/estimators/extended_kalman_filter.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

#include "stobench/plants/mass_spring.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/random.h"
#include "stobench/plants/sampled_run.h"
#include "stobench/plants/two_link_arm.h"
#include "tests/support/allocation_counter.h"

namespace stobench {
namespace {

using PendulumModel = PlantNominalModel<Pendulum>;
using Ekf = ExtendedKalmanFilter<PendulumModel>;

/// The paper's pendulum with viscous friction only: a smooth plant the EKF's model matches.
PendulumModel smooth_pendulum() {
  Pendulum p = Pendulum::paper();
  p.joint_friction.coulomb = 0.0;
  return PendulumModel(p, NominalTerms{.gravity = true, .viscous_friction = true, .dry_friction = false});
}

EkfParams<1> params(double r, double q_v, double p_q, double p_v) {
  return {Vec<1>(r), Vec<1>(q_v), Vec<1>(p_q), Vec<1>(p_v)};
}

/// The two-sided 95 % interval of χ²(ν), by the Wilson–Hilferty cube-root normal approximation
/// (Johnson, Kotz and Balakrishnan, "Continuous Univariate Distributions", vol. 1, §18.8; error
/// below 0.1 % of the quantile for ν >= 100).
std::pair<double, double> chi_square_95(double nu) {
  const double z = 1.959963984540054, c = 2.0 / (9.0 * nu);
  return {nu * std::pow(1.0 - c - z * std::sqrt(c), 3), nu * std::pow(1.0 - c + z * std::sqrt(c), 3)};
}

TEST(ExtendedKalmanFilter, JacobianMatchesFiniteDifferencesOfTheProcessModel) {
  // The autodiff Jacobian of the RK4 step, with the Coulomb term smoothed by tanh, against
  // central differences of the same step on doubles (h = 1e-6: truncation ~h² and rounding
  // ~1e-16/h, both below the 1e-7 relative band).
  Pendulum p = Pendulum::paper();
  const PendulumModel model(p, NominalTerms{.gravity = true,
                                            .viscous_friction = true,
                                            .dry_friction = true,
                                            .dry_friction_sign = SignFunction::tanh(0.05)});
  ExtendedKalmanFilter<PendulumModel, true> ekf(
      model, {Vec<1>(1e-4), Vec<1>(1.0), Vec<1>(1.0), Vec<1>(1.0), Vec<1>(1.0), Vec<1>(1.0), 0.1}, 1e-2);
  using S = Vec<3>;
  const S x(0.3, 0.02, 4.0);
  const Vec<1> u(0.7);
  // F as propagate computes it: the derivative parts of the same transition on dual numbers.
  using J = Dual<3>;
  Vec<3, J> xj;
  for (int i = 0; i < 3; ++i) xj[i] = J(x[i], i);
  const Vec<3, J> next = ekf.transition<J>(0.0, xj, u);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6;
      S plus = x, minus = x;
      plus[j] += h;
      minus[j] -= h;
      const double fd = (ekf.transition<double>(0.0, plus, u)[i] - ekf.transition<double>(0.0, minus, u)[i]) / (2 * h);
      EXPECT_NEAR(next[i].v[j], fd, 1e-7 * std::max(1.0, std::abs(fd))) << "F(" << i << ", " << j << ")";
    }
  }
}

TEST(ExtendedKalmanFilter, TransitionAndJacobianAreTheRk4PolynomialOnALinearModel) {
  // On a linear model x' = A x + g (a mass-spring-damper, q'' = (u - k q - c q')/m), one RK4 step
  // in closed form is phi = T x + S g with T = I + hA + (hA)^2/2 + (hA)^3/6 + (hA)^4/24 and
  // S = h (I + hA/2 + (hA)^2/6 + (hA)^3/24) (the RK4 stability polynomial; Butcher, "Numerical
  // Methods for Ordinary Differential Equations", 3rd ed., Wiley 2016, section 23), and its
  // Jacobian F is T, so propagate turns P into T P T^T + Q. Both sides evaluate the same
  // polynomials in another order: they agree to rounding (1e-14 on entries of order 1), while a
  // wrong stage (x3 from k1 instead of k2) moves phi and F by O(h^3 |A|^2), about 1e-4 at h = 0.05.
  using Model = PlantNominalModel<MassSpring>;
  const MassSpring spring{.mass = 2.0, .stiffness = 8.0, .joint_friction = {.coulomb = 0.0, .viscous = 0.6}};
  const Model model(spring, NominalTerms{.gravity = true, .viscous_friction = true, .dry_friction = false});
  const double h = 0.05, u = 0.7;
  ExtendedKalmanFilter<Model> ekf(model, params(1e-6, 1.0, 1e-2, 1.0), h);
  Mat<2> a;
  a << 0.0, 1.0, -spring.stiffness / spring.mass, -0.6 / spring.mass;
  const Mat<2> ha = h * a, i = Mat<2>::Identity();
  const Mat<2> t = i + ha + ha * ha / 2.0 + ha * ha * ha / 6.0 + ha * ha * ha * ha / 24.0;
  const Mat<2> s = h * (i + ha / 2.0 + ha * ha / 6.0 + ha * ha * ha / 24.0);
  const Vec<2> x(0.3, -1.2), g(0.0, u / spring.mass);
  const Vec<2> expected = t * x + s * g, phi = ekf.transition<double>(0.0, x, Vec<1>(u));
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(phi[k], expected[k], 1e-14) << "phi entry " << k;
  ekf.reset({Vec<1>(x[0]), Vec<1>(x[1])});
  Mat<2> p;
  p << 0.5, 0.1, 0.1, 2.0;
  ekf.set_covariance(p);
  ekf.propagate(Vec<1>(u));
  const Mat<2> expected_p = t * p * t.transpose() + ekf.process_noise();
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(ekf.state()[k], expected[k], 1e-14) << "state entry " << k;
    for (int l = 0; l < 2; ++l)
      EXPECT_NEAR(ekf.covariance()(k, l), expected_p(k, l), 1e-14) << "P(" << k << ", " << l << ")";
  }
}

TEST(ExtendedKalmanFilter, NeesIsInsideItsChiSquareInterval) {
  // Monte Carlo consistency (Bar-Shalom et al. §5.4.2): truth x_{k+1} = φ(x_k, u_k) + w_k,
  // w ~ N(0, Q), x_0 ~ N(x̂_0, P_0), y = q + v, v ~ N(0, r). For a consistent filter the NEES
  // e_kᵀ P_k⁻¹ e_k summed over M runs is χ²(M n), n = 2; its average must lie in the 95 %
  // interval of χ²(M n)/M, checked at two times (the seed is fixed, so the test is
  // deterministic; with these seeds both fall inside).
  constexpr int kRuns = 100, kSteps = 300;
  const double delta = 1e-2, r = 1e-4, q_v = 0.5, p_q = 1e-2, p_v = 0.25;
  const Ekf prototype(smooth_pendulum(), params(r, q_v, p_q, p_v), delta);
  const Mat<2> chol_q = prototype.process_noise().llt().matrixL();
  Rng rng(0x5EEDC0FFEEULL);
  std::vector<double> nees_sum(kSteps, 0.0);
  for (int run = 0; run < kRuns; ++run) {
    Ekf ekf = prototype;
    const Estimate<1> xhat0{Vec<1>(0.5), Vec<1>(0.0)};
    ekf.reset(xhat0);
    Vec<2> x(0.5 + std::sqrt(p_q) * rng.standard_normal(), std::sqrt(p_v) * rng.standard_normal());
    for (int k = 0; k < kSteps; ++k) {
      const double t = k * delta;
      const Vec<1> u(0.2 * std::sin(3.0 * t));
      const double y = x[0] + std::sqrt(r) * rng.standard_normal();
      ekf.update(t, Vec<1>(y));
      const Vec<2> e = x - ekf.state();
      nees_sum[k] += e.dot(ekf.covariance().ldlt().solve(e));
      ekf.propagate(u);
      x = ekf.transition<double>(t, x, u) + chol_q * Vec<2>(rng.standard_normal(), rng.standard_normal());
    }
  }
  const auto [low, high] = chi_square_95(2.0 * kRuns);
  for (int k : {kSteps / 2, kSteps - 1}) {
    EXPECT_GT(nees_sum[k], low) << "k = " << k << ", average NEES " << nees_sum[k] / kRuns;
    EXPECT_LT(nees_sum[k], high) << "k = " << k << ", average NEES " << nees_sum[k] / kRuns;
  }
}

TEST(ExtendedKalmanFilter, CovarianceStaysSymmetricPositiveDefiniteFromABadStart) {
  // P_0 with condition number 1e20 and a near-singular correlation; 1e5 steps on noisy data.
  // Joseph form + symmetrization: P exactly symmetric, smallest eigenvalue > 0 at every check.
  const double delta = 1e-3;
  Ekf ekf(smooth_pendulum(), params(1e-6, 1e-2, 1e-12, 1e8), delta);
  ekf.reset({});
  Mat<2> bad;
  bad << 1e-12, 0.999999 * std::sqrt(1e-12 * 1e8), 0.999999 * std::sqrt(1e-12 * 1e8), 1e8;
  ekf.set_covariance(bad);
  Rng rng(99);
  for (int k = 0; k < 100000; ++k) {
    const double t = k * delta;
    ekf.step({t, Vec<1>(0.3 * std::sin(2.0 * t) + 1e-3 * rng.standard_normal()), Vec<1>(0.1)});
    if (k % 100 == 0) {
      const Mat<2>& p = ekf.covariance();
      ASSERT_EQ(p(0, 1), p(1, 0)) << "k = " << k;
      const double min_eigenvalue = Eigen::SelfAdjointEigenSolver<Mat<2>>(p).eigenvalues().minCoeff();
      ASSERT_GT(min_eigenvalue, 0.0) << "k = " << k;
    }
  }
}

TEST(ExtendedKalmanFilter, AugmentedStateEstimatesTheCoulombLevel) {
  // A block (m = 1) with Coulomb friction 2 N the model lacks, driven by u = 6 sin 3t so it
  // mostly slides; the augmented random-walk state must find c = Fc/m = 2 m/s². Averaged over
  // the last second, within 5 % (the tanh smoothing and the sticking phases bias it slightly).
  using Model = PlantNominalModel<MassSpring>;
  const MassSpring block{.mass = 1.0, .stiffness = 0.0, .joint_friction = {.coulomb = 2.0, .viscous = 0.0}};
  const Model model(block, NominalTerms{.gravity = true, .viscous_friction = true, .dry_friction = false});
  const double delta = 1e-3;
  ExtendedKalmanFilter<Model, true> ekf(
      model, {Vec<1>(1e-8), Vec<1>(1e-2), Vec<1>(1e-6), Vec<1>(1.0), Vec<1>(1e-2), Vec<1>(10.0), 1e-2}, delta);
  const auto controller = [](double t, const Vec<1>&, const Vec<1>&) { return Vec<1>(6.0 * std::sin(3.0 * t)); };
  const SampledRun<1> run = simulate_sampled(block, controller, Estimate<1>{}, SamplingOptions{delta, 6.0, {}});
  ekf.reset({});
  double sum = 0.0;
  int count = 0;
  for (const Sample<1>& s : run.samples) {
    ekf.step(s);
    if (s.t >= 5.0) {
      sum += ekf.friction_level()[0];
      ++count;
    }
  }
  EXPECT_NEAR(sum / count, 2.0, 0.1);
}

/// The model with acceleration() only: the EKF keeps the full covariance and differentiates it on
/// dual numbers (its fallback), whatever the model declares.
template <class Model>
struct AccelerationOnly {
  static constexpr int kDim = Model::kDim;
  Model model;
  template <typename T>
  Vec<kDim, T> acceleration(double t, const Vec<kDim, T>& q, const Vec<kDim, T>& qdot, const Vec<kDim, T>& u) const {
    return model.acceleration(t, q, qdot, u);
  }
};

/// The paper's pendulum with a smoothed Coulomb term in its model, so that the Jacobian has all
/// three terms (gravity's cos q, viscous, tanh's derivative).
PendulumModel pendulum_with_smooth_coulomb() {
  return PendulumModel(Pendulum::paper(), NominalTerms{.gravity = true,
                                                       .viscous_friction = true,
                                                       .dry_friction = true,
                                                       .dry_friction_sign = SignFunction::tanh(0.05)});
}

/// Samples of a swinging pendulum with noise, and an input: the filters need not match them, only
/// see the same ones.
template <int N>
std::vector<Sample<N>> swinging_samples(int count, double delta) {
  Rng rng(0xEC0FFEEULL);
  std::vector<Sample<N>> samples(count);
  for (int k = 0; k < count; ++k) {
    Sample<N>& s = samples[k];
    s.t = k * delta;
    for (int j = 0; j < N; ++j) {
      s.y[j] = (0.5 + 0.2 * j) * std::sin((3.0 + j) * s.t) + 1e-3 * rng.standard_normal();
      s.u[j] = 0.2 * std::sin((2.0 + 0.5 * j) * s.t);
    }
  }
  return samples;
}

/// The filters contract (their error poles are inside the unit circle), so two that differ by
/// rounding stay within a few hundred ulps of each other: the largest difference seen over these
/// runs is 2.7e-14 (blocks against the full covariance) relative to 1 + |x_i|, and 1e-13 leaves a
/// margin of 3.7, far below the change a
/// wrong Jacobian entry or covariance block makes (it moves the gain, and the estimates, by many
/// orders of magnitude more within the run).
constexpr double kFilterRounding = 1e-13;

/// Runs two filters (reset here, left at the end of the run) on the same samples and compares
/// their states (q, q̇, c) after every step, within rel (1 + |x_i|).
template <class A, class B>
void expect_same_estimates(A&& a, B&& b, const std::vector<Sample<std::remove_cvref_t<A>::kDim>>& samples, double rel,
                           const char* what) {
  a.reset({});
  b.reset({});
  for (std::size_t k = 0; k < samples.size(); ++k) {
    a.step(samples[k]);
    b.step(samples[k]);
    for (int i = 0; i < std::remove_cvref_t<A>::kStateDim; ++i) {
      ASSERT_NEAR(a.state()[i], b.state()[i], rel * (1.0 + std::abs(b.state()[i])))
          << what << ": step " << k << ", state entry " << i;
    }
  }
}

/// n uncoupled joints, joint j a pendulum of its own (other mass, length, inertia, friction, so
/// that one joint's entries mixed up with another's show): a decoupled model.
template <int N>
class UncoupledPendulums {
 public:
  static constexpr int kDim = N;
  static constexpr bool kDecoupled = true;

  template <typename T>
  Vec<N, T> acceleration(double t, const Vec<N, T>& q, const Vec<N, T>& qdot, const Vec<N, T>& u) const {
    Vec<N, T> a;
    for (int j = 0; j < N; ++j)
      a[j] = joint(j).acceleration(t, Vec<1, T>(q[j]), Vec<1, T>(qdot[j]), Vec<1, T>(u[j]))[0];
    return a;
  }

 private:
  static PendulumModel joint(int j) {
    Pendulum p = Pendulum::paper().perturbed(1.0 + 0.3 * j);
    p.joint_friction.viscous = 0.2 + 0.1 * j;
    return PendulumModel(p, pendulum_with_smooth_coulomb().terms());
  }
};

/// Per-joint parameters that differ from joint to joint.
template <int N>
EkfParams<N> joint_params() {
  EkfParams<N> p;
  for (int j = 0; j < N; ++j) {
    p.measurement_variance[j] = 1e-6 * (1 + j);
    p.acceleration_density[j] = 1.0 + 0.5 * j;
    p.initial_position_variance[j] = 1e-2 / (1 + j);
    p.initial_velocity_variance[j] = 1.0 + j;
    p.friction_walk_density[j] = 1e-2 * (1 + j);
    p.initial_friction_variance[j] = 1.0 + 0.2 * j;
  }
  p.friction_sign_width = 0.05;
  return p;
}

/// The full filter's covariance of a decoupled model is block diagonal (every entry between two
/// coordinates exactly zero: the block form drops nothing), and its blocks are the block filter's
/// to rel relative to the standard deviations, rel sqrt(P_ii P_kk).
template <class Blocks, class Full>
void expect_same_covariance(const Blocks& blocks, const Full& full, double rel) {
  const auto p_blocks = blocks.covariance(), p_full = full.covariance();
  for (int i = 0; i < Full::kStateDim; ++i) {
    for (int k = 0; k < Full::kStateDim; ++k) {
      const int n = Full::kDim;
      if (i % n != k % n) {
        ASSERT_EQ(p_full(i, k), 0.0) << "entry (" << i << ", " << k << ") couples two coordinates";
      } else {
        ASSERT_NEAR(p_blocks(i, k), p_full(i, k), rel * std::sqrt(p_full(i, i) * p_full(k, k)))
            << "(" << i << ", " << k << ")";
      }
    }
  }
}

template <bool kAugment>
void expect_blocks_are_the_full_filter() {
  constexpr int N = 3;
  using Model = UncoupledPendulums<N>;
  using Full = ExtendedKalmanFilter<AccelerationOnly<Model>, kAugment>;
  using Blocks = ExtendedKalmanFilter<Model, kAugment>;
  static_assert(Full::kBlocks == 1 && Blocks::kBlocks == N);
  const double delta = 1e-3;
  const std::vector<Sample<N>> samples = swinging_samples<N>(3000, delta);
  Full full({Model{}}, joint_params<N>(), delta);
  Blocks blocks(Model{}, joint_params<N>(), delta);
  expect_same_estimates(blocks, full, samples, kFilterRounding, "blocks against full");
  expect_same_covariance(blocks, full, kFilterRounding);
}

TEST(ExtendedKalmanFilter, BlockCovarianceOfADecoupledModelIsTheFullFilter) {
  expect_blocks_are_the_full_filter<false>();
  expect_blocks_are_the_full_filter<true>();
}

/// step() runs update then propagate in one flattened function (the call of the studies and the
/// benchmarks); the closed loop of plants/sampled_run.h calls the two apart. Same numbers, bit for
/// bit, state and covariance after every sample.
template <bool kAugment>
void expect_step_is_update_then_propagate() {
  constexpr int N = 3;
  using Filter = ExtendedKalmanFilter<UncoupledPendulums<N>, kAugment>;
  const double delta = 1e-3;
  Filter stepped(UncoupledPendulums<N>{}, joint_params<N>(), delta);
  Filter apart = stepped;
  stepped.reset({});
  apart.reset({});
  const std::vector<Sample<N>> samples = swinging_samples<N>(2000, delta);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    stepped.step(samples[k]);
    apart.update(samples[k].t, samples[k].y);
    apart.propagate(samples[k].u);
    ASSERT_TRUE((stepped.state().array() == apart.state().array()).all()) << "step " << k;
    ASSERT_TRUE((stepped.covariance().array() == apart.covariance().array()).all()) << "step " << k;
  }
}

TEST(ExtendedKalmanFilter, StepIsUpdateThenPropagateBitForBit) {
  expect_step_is_update_then_propagate<false>();
  expect_step_is_update_then_propagate<true>();
}

TEST(ExtendedKalmanFilter, BlockStepAllocatesNothing) {
  using Filter = ExtendedKalmanFilter<UncoupledPendulums<3>, true>;
  const std::vector<Sample<3>> samples = swinging_samples<3>(100, 1e-3);
  Filter ekf(UncoupledPendulums<3>{}, joint_params<3>(), 1e-3);
  ekf.reset({});
  static_assert(noexcept(ekf.step(samples[0])));
  EXPECT_EQ(testing::count_allocations([&] {
              for (const Sample<3>& s : samples) ekf.step(s);
            }),
            0u);
}

TEST(ExtendedKalmanFilter, CoupledArmKeepsTheFullCovariance) {
  // The two-link arm's inertia couples its joints: its filter keeps the full covariance, and
  // after a few steps the entries between the joints are far from zero (a block form would
  // drop them): the correlation of q̇1 with q2, exactly 0 in a block form, is above 1e-3.
  using ArmModel = PlantNominalModel<TwoLinkArm>;
  static_assert(!DecoupledModel<ArmModel>);
  using Filter = ExtendedKalmanFilter<ArmModel>;
  static_assert(Filter::kBlocks == 1);
  const double delta = 1e-3;
  Filter ekf(ArmModel(TwoLinkArm{}, {}), joint_params<2>(), delta);
  ekf.reset({});
  for (const Sample<2>& s : swinging_samples<2>(200, delta)) ekf.step(s);
  const Mat<4> p = ekf.covariance();
  const double correlation = p(2, 1) / std::sqrt(p(2, 2) * p(1, 1));
  EXPECT_GT(std::abs(correlation), 1e-3) << "q̇1 and q2";
}

TEST(ExtendedKalmanFilter, RejectsAnExactCoulombSignInItsModel) {
  const PendulumModel exact(Pendulum::paper(),
                            NominalTerms{.gravity = true, .viscous_friction = true, .dry_friction = true});
  EXPECT_THROW(Ekf(exact, params(1e-4, 1.0, 1.0, 1.0), 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
