#include "stobench/estimators/luenberger_observer.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <complex>

#include "stobench/plants/mass_spring.h"
#include "stobench/plants/nominal_model.h"

namespace stobench {
namespace {

using Model = PlantNominalModel<MassSpring>;

Model frictionless(double stiffness) {
  return Model(MassSpring{.mass = 2.0, .stiffness = stiffness, .joint_friction = {}}, NominalTerms{});
}

Eigen::Matrix2d posterior_error_map(double l1, double l2, double delta) {
  // e_{k+1} = (I − L C) Φ e_k for the corrected (posterior) error.
  const Eigen::Matrix2d phi{{1.0, delta}, {0.0, 1.0}};
  const Eigen::Matrix2d i_lc{{1.0 - l1, 0.0}, {-l2, 1.0}};
  return i_lc * phi;
}

TEST(LuenbergerObserver, GainsPlaceTheMappedPoles) {
  // The characteristic polynomial of (I − L C) Φ (the spectrum of Φ (I − L C)) is
  // (z − z1)(z − z2) with z_i = exp(s_i δ), s_i the roots of s² + 2ζωn s + ωn²: trace and
  // determinant match z1 + z2 and z1 z2 to rounding (1e-14 at |z| ≈ 1). Compared through the
  // polynomial, not an eigen-solver, which loses half the digits at the double root ζ = 1.
  for (double zeta : {0.3, 1.0 / std::sqrt(2.0), 1.0, 2.5}) {
    const double omega_n = 40.0, delta = 2e-3;
    const PoleMatchedGains g = pole_matched_gains(omega_n, zeta, delta);
    const Eigen::Matrix2d map = posterior_error_map(g.l1, g.l2, delta);
    const std::complex<double> root = std::sqrt(std::complex<double>(zeta * zeta - 1.0));
    const std::complex<double> z1 = std::exp(omega_n * (-zeta + root) * delta);
    const std::complex<double> z2 = std::exp(omega_n * (-zeta - root) * delta);
    EXPECT_NEAR(map.trace(), (z1 + z2).real(), 1e-14) << "zeta " << zeta;
    EXPECT_NEAR(map.determinant(), (z1 * z2).real(), 1e-14) << "zeta " << zeta;
  }
}

TEST(LuenbergerObserver, ErrorFollowsTheDesignedDiscreteDynamicsExactly) {
  // A frictionless mass with no spring under a constant force: the truth is q = q0 + v0 t +
  // (u/m) t²/2, which the prediction integrates exactly, so e_k = ((I − L C) Φ)^k e_0.
  const double delta = 1e-3, u = 3.0, mass = 2.0, q0 = 0.4, v0 = -1.0;
  LuenbergerObserver<Model> observer(frictionless(0.0), {Vec<1>(30.0), Vec<1>(0.6)}, delta);
  observer.reset({});
  const Eigen::Matrix2d map = posterior_error_map(observer.l1()[0], observer.l2()[0], delta);
  Eigen::Vector2d predicted;
  for (int k = 0; k <= 800; ++k) {
    const double t = k * delta;
    const double q = q0 + v0 * t + 0.5 * (u / mass) * t * t, v = v0 + (u / mass) * t;
    const Estimate<1> x = observer.step({t, Vec<1>(q), Vec<1>(u)});
    const Eigen::Vector2d e(q - x.q[0], v - x.qdot[0]);
    if (k == 0) {
      predicted = e;
    } else {
      predicted = map * predicted;
      // Rounding of the truth and the estimate: |q| ~ 1, 800 steps, 1e-11 absolute.
      ASSERT_NEAR(e[0], predicted[0], 1e-11) << "k = " << k;
      ASSERT_NEAR(e[1], predicted[1], 1e-9) << "k = " << k;
    }
  }
  EXPECT_LT(predicted.norm(), 1e-4);  // it did decay: e^{−ζωn t} = e^{−14.4} at t = 0.8 s
}

TEST(LuenbergerObserver, DecaysAtTheDesignedRateOnALinearOscillator) {
  // Undamped oscillator m q̈ + k q = 0 (ω0 = 10 rad/s), q = cos(ω0 t). The model uses the measured
  // position, so the error dynamics are the designed ones up to the zero-order-hold residue;
  // the envelope of |e1| must decay like e^{−ζωn t}, measured rate within 5 % (the band).
  const double mass = 2.0, stiffness = 200.0, omega0 = 10.0, delta = 1e-4;
  const double omega_n = 50.0, zeta = 0.5, rate = zeta * omega_n;
  LuenbergerObserver<Model> observer(frictionless(stiffness), {Vec<1>(omega_n), Vec<1>(zeta)}, delta);
  ASSERT_NEAR(std::sqrt(stiffness / mass), omega0, 1e-12);
  Estimate<1> start;
  start.q[0] = 2.0;  // e1(0) = −1
  observer.reset(start);
  const double period = 2.0 * M_PI / (omega_n * std::sqrt(1.0 - zeta * zeta));
  const auto envelope = [&](double from, double to, const std::vector<double>& t, const std::vector<double>& e) {
    double m = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= from && t[k] < to) m = std::max(m, std::abs(e[k]));
    return m;
  };
  std::vector<double> t, e1;
  for (int k = 0; k * delta < 0.4; ++k) {
    const double tk = k * delta;
    const Estimate<1> x = observer.step({tk, Vec<1>(std::cos(omega0 * tk)), Vec<1>(0.0)});
    t.push_back(tk);
    e1.push_back(std::cos(omega0 * tk) - x.q[0]);
  }
  // Two windows of one damped period each, 0.1 s and 0.3 s in (envelope e^{−2.5} and e^{−7.5}).
  const double a = envelope(0.1, 0.1 + period, t, e1), b = envelope(0.3, 0.3 + period, t, e1);
  const double measured = std::log(a / b) / 0.2;
  EXPECT_NEAR(measured / rate, 1.0, 0.05) << "measured decay rate " << measured << " 1/s, designed " << rate;
}

TEST(LuenbergerObserver, RejectsBadGains) {
  EXPECT_THROW(LuenbergerObserver<Model>(frictionless(0.0), {Vec<1>(0.0), Vec<1>(1.0)}, 1e-3), std::invalid_argument);
  EXPECT_THROW(LuenbergerObserver<Model>(frictionless(0.0), {Vec<1>(10.0), Vec<1>(-1.0)}, 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
