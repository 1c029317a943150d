#pragma once
// Floors for the step-cost benchmarks of the linear baselines (Luenberger, high-gain, steady-state
// Kalman CV/CA): each estimator's step written by hand on plain doubles, coordinate by coordinate,
// with the gains the estimator designs at construction (design is not timed). As for the
// super-twisting floors (bench/timing/step_floors.h), tests/bench/timing/step_floors_test.cc checks that each
// floor computes the estimator's estimates.
//
// The model is the paper's pendulum per coordinate (bench/timing/decoupled_pendulum_model.h):
//   f_j = (u_j − (M g L/2) sin q_j − Vs q̇_j) / J.

#include <cmath>

#include "bench/timing/decoupled_pendulum_model.h"
#include "stobench/estimators/portable_trig.h"
#include "stobench/estimators/types.h"

namespace stobench {

/// The paper's model constants, read once from the benchmark model.
struct PendulumFloorModel {
  double inertia, gravity_torque, viscous;

  template <int N>
  explicit PendulumFloorModel(const DecoupledPendulumModel<N>& m)
      : inertia(m.inertia()), gravity_torque(m.gravity_torque()), viscous(m.viscous()) {}

  double f(double q, double qdot, double u) const {
    return (u - gravity_torque * portable_sin(q) - viscous * qdot) / inertia;
  }
};

/// Luenberger predictor-corrector (estimators/luenberger_observer.h):
///   x̂ = x̂⁻ + L (y − x̂1⁻);   x̂1⁻ = x̂1 + δ x̂2 + δ²/2 a,  x̂2⁻ = x̂2 + δ a,  a = f(y, x̂2, u).
template <int N>
class LuenbergerFloor {
 public:
  static constexpr int kDim = N;

  LuenbergerFloor(const Vec<N>& l1, const Vec<N>& l2, double delta, const DecoupledPendulumModel<N>& m)
      : model_(m), delta_(delta) {
    for (int j = 0; j < N; ++j) {
      l1_[j] = l1[j];
      l2_[j] = l2[j];
    }
  }

  void reset(const Estimate<N>& x0) {
    for (int j = 0; j < N; ++j) {
      prior_q_[j] = q_[j] = x0.q[j];
      prior_qdot_[j] = qdot_[j] = x0.qdot[j];
    }
  }

  void step(const Sample<N>& s) {
    const double half_delta2 = 0.5 * delta_ * delta_;
    // Not unrolled first, so that it vectorizes at n = 2 too (see SuperTwistingExplicitFloor in
    // bench/timing/step_floors.h).
#pragma GCC unroll 1
    for (int j = 0; j < N; ++j) {
      const double e = s.y[j] - prior_q_[j];
      q_[j] = prior_q_[j] + l1_[j] * e;
      qdot_[j] = prior_qdot_[j] + l2_[j] * e;
      const double a = model_.f(s.y[j], qdot_[j], s.u[j]);
      prior_q_[j] = q_[j] + delta_ * qdot_[j] + half_delta2 * a;
      prior_qdot_[j] = qdot_[j] + delta_ * a;
    }
  }

  double q(int j) const { return q_[j]; }
  double qdot(int j) const { return qdot_[j]; }

 private:
  PendulumFloorModel model_;
  double delta_;
  double l1_[N], l2_[N];
  double q_[N], qdot_[N], prior_q_[N], prior_qdot_[N];
};

/// High-gain observer, bilinear form (estimators/high_gain_observer.h), h = δ/2:
///   x̂_{k+1} = (I − h A_o)⁻¹ (r_k + h L y_{k+1}),
///   r_k = ((1 − h l1) x̂1 + h x̂2 + h l1 y_k,  −h l2 x̂1 + x̂2 + δ f_k + h l2 y_k).
template <int N>
class HighGainFloor {
 public:
  static constexpr int kDim = N;

  HighGainFloor(const Vec<N>& a1, const Vec<N>& a2, const Vec<N>& epsilon, double delta,
                const DecoupledPendulumModel<N>& m)
      : model_(m), delta_(delta), h_(0.5 * delta) {
    for (int j = 0; j < N; ++j) {
      l1_[j] = a1[j] / epsilon[j];
      l2_[j] = a2[j] / (epsilon[j] * epsilon[j]);
      // (I − h A_o) = [[1 + h l1, −h], [h l2, 1]]; its inverse by the adjugate, as Eigen does.
      const double m00 = 1.0 + h_ * l1_[j], m01 = -h_, m10 = h_ * l2_[j], m11 = 1.0;
      const double inverse_det = 1.0 / (m00 * m11 - m10 * m01);
      inv_[j][0] = m11 * inverse_det;
      inv_[j][1] = -m01 * inverse_det;
      inv_[j][2] = -m10 * inverse_det;
      inv_[j][3] = m00 * inverse_det;
    }
  }

  void reset(const Estimate<N>& x0) {
    for (int j = 0; j < N; ++j) {
      q_[j] = x0.q[j];
      qdot_[j] = x0.qdot[j];
    }
    has_step_ = false;
  }

  void step(const Sample<N>& s) {
    if (has_step_) {
      for (int j = 0; j < N; ++j) {
        const double b0 = r0_[j] + h_ * s.y[j] * l1_[j];
        const double b1 = r1_[j] + h_ * s.y[j] * l2_[j];
        q_[j] = inv_[j][0] * b0 + inv_[j][1] * b1;
        qdot_[j] = inv_[j][2] * b0 + inv_[j][3] * b1;
      }
    }
#pragma GCC unroll 1
    for (int j = 0; j < N; ++j) {
      const double f = model_.f(s.y[j], qdot_[j], s.u[j]);
      r0_[j] = (1.0 - h_ * l1_[j]) * q_[j] + h_ * qdot_[j] + h_ * l1_[j] * s.y[j];
      r1_[j] = -h_ * l2_[j] * q_[j] + qdot_[j] + delta_ * f + h_ * l2_[j] * s.y[j];
    }
    has_step_ = true;
  }

  double q(int j) const { return q_[j]; }
  double qdot(int j) const { return qdot_[j]; }

 private:
  PendulumFloorModel model_;
  double delta_, h_;
  double l1_[N], l2_[N], inv_[N][4];
  double q_[N], qdot_[N], r0_[N] = {}, r1_[N] = {};
  bool has_step_ = false;
};

/// Steady-state Kalman filter on a chain of kOrder integrators (estimators/kalman_filter.h):
///   x̂ = x̂⁻ + K (y − x̂1⁻),  x̂⁻ = F x̂,  F_ij = δ^{j−i}/(j−i)!  (the input is ignored).
template <int N, int kOrder>
class KalmanFloor {
  static_assert(kOrder == 2 || kOrder == 3, "constant velocity (2) or constant acceleration (3)");

 public:
  static constexpr int kDim = N;

  /// gain(j) is coordinate j's steady-state gain K (length kOrder).
  template <class GainOf>
  KalmanFloor(GainOf gain, double delta) : delta_(delta), half_delta2_(0.5 * delta * delta) {
    for (int j = 0; j < N; ++j)
      for (int i = 0; i < kOrder; ++i) k_[j][i] = gain(j)[i];
  }

  void reset(const Estimate<N>& x0) {
    for (int j = 0; j < N; ++j) {
      x_[j][0] = x0.q[j];
      x_[j][1] = x0.qdot[j];
      if constexpr (kOrder == 3) x_[j][2] = 0.0;
    }
  }

  void step(const Sample<N>& s) {
    for (int j = 0; j < N; ++j) {
      double* x = x_[j];
      const double e = s.y[j] - x[0];
      for (int i = 0; i < kOrder; ++i) x[i] += k_[j][i] * e;
      q_[j] = x[0];
      qdot_[j] = x[1];
      if constexpr (kOrder == 2) {
        x[0] += delta_ * x[1];
      } else {
        x[0] += delta_ * x[1] + half_delta2_ * x[2];
        x[1] += delta_ * x[2];
      }
    }
  }

  double q(int j) const { return q_[j]; }
  double qdot(int j) const { return qdot_[j]; }

 private:
  double delta_, half_delta2_;
  double k_[N][kOrder];
  double x_[N][kOrder];
  double q_[N], qdot_[N];
};

}  // namespace stobench
