#pragma once
// The floor of the EKF step-cost benchmarks: the extended Kalman filter of
// estimators/extended_kalman_filter.h (default configuration: state (q, q̇), no friction
// augmentation) written by hand as n scalar 2-state filters on plain doubles, with the
// covariance kept as its three distinct entries (a symmetric update), the RK4 transition and its
// Jacobian propagated by hand instead of by automatic differentiation; and the friction-augmented
// EKF (state (q, q̇, c)) the same way, EkfFrictionFloor below.
//
// For n uncoupled coordinates (bench/timing/decoupled_pendulum_model.h) with diagonal P0, R and
// block-diagonal Q, the filter's 2n × 2n covariance stays block diagonal, so n scalar filters are
// the same math as the full filter.
//
// Per coordinate, with f(q, v) = (u − (M g L/2) sin q − Vs v) / J:
//   update:    K = P⁻ Hᵀ / (p11 + r), x += K (y − q), P⁺ = (I − K H) P⁻ (I − K H)ᵀ + r K Kᵀ (Joseph);
//   propagate: x⁻ = RK4(x, u, δ), F = ∂RK4/∂x, P⁻ = F P⁺ Fᵀ + Q,
//              Q = q_v [[δ³/3, δ²/2], [δ²/2, δ]] (white acceleration, Bar-Shalom et al. §6.2.2).

#include <cmath>

#include "bench/timing/step_floors_linear.h"
#include "stobench/estimators/extended_kalman_filter.h"
#include "stobench/estimators/portable_trig.h"

namespace stobench {

/// The filters' sine, bit for bit (portable_trig.h): its scalar entry for one coordinate, as the
/// filter's dual numbers take it, and the branch-free form that a loop over n coordinates vectorizes.
template <int N>
[[gnu::always_inline]] inline SinCos floor_sincos(double q) {
  if constexpr (N == 1) {
    return portable_sincos_scalar(q);
  } else {
    return portable_sincos(q);
  }
}

/// n scalar 2-state filters in structure-of-arrays form: one array of n doubles per state and
/// covariance entry. The coordinates are uncoupled, so every update and then every propagation is
/// the same math as coordinate by coordinate, in loops over the coordinates that a compiler may
/// vectorize (portable_sincos, the filter's sine, is branch-free and inlined; floor_sincos). The same class
/// steps K Monte Carlo replicates of one filter together, one coordinate per replicate
/// (bench/timing/replicate_batching_benchmark.cc).
template <int N>
class EkfFloor {
 public:
  static constexpr int kDim = N;

  EkfFloor(const EkfParams<N>& params, double delta, const DecoupledPendulumModel<N>& m)
      : model_(m), delta_(delta), rk4_weight_(delta / 6.0), inverse_inertia_(1.0 / m.inertia()) {
    for (int j = 0; j < N; ++j) {
      const double qv = params.acceleration_density[j];
      r_[j] = params.measurement_variance[j];
      p0_11_[j] = params.initial_position_variance[j];
      p0_22_[j] = params.initial_velocity_variance[j];
      q11_[j] = qv * delta * delta * delta / 3.0;
      q12_[j] = qv * delta * delta / 2.0;
      q22_[j] = qv * delta;
    }
  }

  void reset(const Estimate<N>& x0) {
    for (int j = 0; j < N; ++j) {
      q_[j] = x0.q[j];
      v_[j] = x0.qdot[j];
      p11_[j] = p0_11_[j];
      p12_[j] = 0.0;
      p22_[j] = p0_22_[j];
    }
  }

  void step(const Sample<N>& s) {
    for (int j = 0; j < N; ++j) update(j, s.y[j]);
    for (int j = 0; j < N; ++j) propagate(j, s.u[j]);
  }

  /// The posterior estimate of coordinate j after the last step.
  double q(int j) const { return q_est_[j]; }
  double qdot(int j) const { return qdot_est_[j]; }

 private:
  [[gnu::always_inline]] void update(int j, double y) {
    const double r = r_[j];
    const double inverse_s = 1.0 / (p11_[j] + r);
    const double k1 = p11_[j] * inverse_s, k2 = p12_[j] * inverse_s;
    const double e = y - q_[j];
    q_[j] += k1 * e;
    v_[j] += k2 * e;
    // Joseph form with I − K H = [[1 − k1, 0], [−k2, 1]].
    const double a = 1.0 - k1;
    const double p11 = a * a * p11_[j] + r * k1 * k1;
    const double p12 = a * (p12_[j] - k2 * p11_[j]) + r * k1 * k2;
    const double p22 = p22_[j] - 2.0 * k2 * p12_[j] + k2 * k2 * p11_[j] + r * k2 * k2;
    p11_[j] = p11;
    p12_[j] = p12;
    p22_[j] = p22;
    q_est_[j] = q_[j];
    qdot_est_[j] = v_[j];
  }

  /// The state derivative (q̇, f) at (q, v) and its Jacobian applied to the tangent columns
  /// (tq, tv): d(q̇) = tv, d(f) = (−(MgL/2) cos q tq − Vs tv) / J.
  struct Stage {
    double dq, dv;            // derivative
    double dq_t[2], dv_t[2];  // its tangents, one per initial-state direction
  };

  [[gnu::always_inline]] Stage derivative(double q, double v, const double tq[2], const double tv[2], double u) const {
    const SinCos sc = floor_sincos<N>(q);
    const double g = model_.gravity_torque, c = model_.viscous;
    Stage st;
    st.dq = v;
    st.dv = ((u - g * sc.sin) - c * v) * inverse_inertia_;
    for (int i = 0; i < 2; ++i) {
      st.dq_t[i] = tv[i];
      st.dv_t[i] = (-(sc.cos * tq[i]) * g - tv[i] * c) * inverse_inertia_;
    }
    return st;
  }

  [[gnu::always_inline]] void propagate(int j, double u) {
    const double h = delta_;
    const double x0 = q_[j], x1 = v_[j];
    // RK4 on the state and, column by column, on the tangent matrix ∂x/∂x0 (the identity at x).
    const double t_identity_q[2] = {1.0, 0.0}, t_identity_v[2] = {0.0, 1.0};
    const Stage k1 = derivative(x0, x1, t_identity_q, t_identity_v, u);
    double tq[2], tv[2];
    const auto advance = [&](const Stage& k, double step, double& q, double& v) {
      q = x0 + step * k.dq;
      v = x1 + step * k.dv;
      for (int i = 0; i < 2; ++i) {
        tq[i] = t_identity_q[i] + step * k.dq_t[i];
        tv[i] = t_identity_v[i] + step * k.dv_t[i];
      }
    };
    double q, v;
    advance(k1, 0.5 * h, q, v);
    const Stage k2 = derivative(q, v, tq, tv, u);
    advance(k2, 0.5 * h, q, v);
    const Stage k3 = derivative(q, v, tq, tv, u);
    advance(k3, h, q, v);
    const Stage k4 = derivative(q, v, tq, tv, u);
    const double w = rk4_weight_;
    q_[j] = x0 + w * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
    v_[j] = x1 + w * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
    double f[2][2];
    for (int i = 0; i < 2; ++i) {
      f[0][i] = t_identity_q[i] + w * (k1.dq_t[i] + 2.0 * k2.dq_t[i] + 2.0 * k3.dq_t[i] + k4.dq_t[i]);
      f[1][i] = t_identity_v[i] + w * (k1.dv_t[i] + 2.0 * k2.dv_t[i] + 2.0 * k3.dv_t[i] + k4.dv_t[i]);
    }
    // P⁻ = F P Fᵀ + Q on the three distinct entries.
    const double p11 = p11_[j], p12 = p12_[j], p22 = p22_[j];
    const double fp00 = f[0][0] * p11 + f[0][1] * p12, fp01 = f[0][0] * p12 + f[0][1] * p22;
    const double fp10 = f[1][0] * p11 + f[1][1] * p12, fp11 = f[1][0] * p12 + f[1][1] * p22;
    p11_[j] = fp00 * f[0][0] + fp01 * f[0][1] + q11_[j];
    p12_[j] = fp00 * f[1][0] + fp01 * f[1][1] + q12_[j];
    p22_[j] = fp10 * f[1][0] + fp11 * f[1][1] + q22_[j];
  }

  PendulumFloorModel model_;
  double delta_, rk4_weight_, inverse_inertia_;  // rk4_weight_ = δ / 6, as the filter keeps it
  double r_[N], p0_11_[N], p0_22_[N], q11_[N], q12_[N], q22_[N];
  double q_[N], v_[N], p11_[N], p12_[N], p22_[N];
  double q_est_[N], qdot_est_[N];
};

/// The floor of the friction-augmented EKF (ExtendedKalmanFilter<Model, true>): n scalar 3-state
/// filters, state (q, q̇, c) with c the level of a Coulomb term the model lacks,
///   q̇' = f(q, q̇, u) − c tanh(q̇ / w),  c' = 0 (a random walk of density q_c),
/// the same RK4 with its Jacobian propagated by hand on the three tangent directions, the
/// covariance kept as its six distinct entries, Joseph update with H = [1 0 0]:
///   P⁺_ij = P_ij − k_i P_0j − k_j (P_i0 − k_i P_00) + r k_i k_j,  K = P e_0 / (P_00 + r);
/// Q = q_v [[δ³/3, δ²/2], [δ²/2, δ]] on (q, q̇) and q_c δ on c.
template <int N>
class EkfFrictionFloor {
 public:
  static constexpr int kDim = N;

  EkfFrictionFloor(const EkfParams<N>& params, double delta, const DecoupledPendulumModel<N>& m)
      : model_(m),
        delta_(delta),
        rk4_weight_(delta / 6.0),
        inverse_inertia_(1.0 / m.inertia()),
        inverse_width_(1.0 / params.friction_sign_width) {
    for (int j = 0; j < N; ++j) {
      const double qv = params.acceleration_density[j];
      r_[j] = params.measurement_variance[j];
      p0_[j][0] = params.initial_position_variance[j];
      p0_[j][1] = params.initial_velocity_variance[j];
      p0_[j][2] = params.initial_friction_variance[j];
      q_[j][kQQ] = qv * delta * delta * delta / 3.0;
      q_[j][kQV] = qv * delta * delta / 2.0;
      q_[j][kVV] = qv * delta;
      q_[j][kCC] = params.friction_walk_density[j] * delta;
    }
  }

  void reset(const Estimate<N>& x0) {
    for (int j = 0; j < N; ++j) {
      x_[j][0] = x0.q[j];
      x_[j][1] = x0.qdot[j];
      x_[j][2] = 0.0;
      for (double& e : p_[j]) e = 0.0;
      p_[j][kQQ] = p0_[j][0];
      p_[j][kVV] = p0_[j][1];
      p_[j][kCC] = p0_[j][2];
    }
  }

  void step(const Sample<N>& s) {
    for (int j = 0; j < N; ++j) {
      update(j, s.y[j]);
      propagate(j, s.u[j]);
    }
  }

  double q(int j) const { return q_est_[j]; }
  double qdot(int j) const { return qdot_est_[j]; }
  double friction_level(int j) const { return c_est_[j]; }

 private:
  // The six distinct entries of the symmetric 3 × 3 covariance, row by row of its upper triangle.
  static constexpr int kQQ = 0, kQV = 1, kQC = 2, kVV = 3, kVC = 4, kCC = 5;
  static constexpr int index(int i, int k) {
    constexpr int kIndex[3][3] = {{kQQ, kQV, kQC}, {kQV, kVV, kVC}, {kQC, kVC, kCC}};
    return kIndex[i][k];
  }

  void update(int j, double y) {
    double* x = x_[j];
    double* p = p_[j];
    const double r = r_[j];
    const double inverse_s = 1.0 / (p[kQQ] + r);
    const double k[3] = {p[kQQ] * inverse_s, p[kQV] * inverse_s, p[kQC] * inverse_s};
    const double e = y - x[0];
    for (int i = 0; i < 3; ++i) x[i] += k[i] * e;
    double updated[6];
    for (int i = 0; i < 3; ++i) {
      for (int l = i; l < 3; ++l) {
        updated[index(i, l)] =
            p[index(i, l)] - k[i] * p[index(0, l)] - k[l] * (p[index(i, 0)] - k[i] * p[kQQ]) + r * k[i] * k[l];
      }
    }
    for (int m = 0; m < 6; ++m) p[m] = updated[m];
    q_est_[j] = x[0];
    qdot_est_[j] = x[1];
    c_est_[j] = x[2];
  }

  /// The state derivative (q̇, f − c s, 0) at (q, v, c), s = tanh(v / w), and its Jacobian on the
  /// tangent columns (tq, tv, tc): d(f − c s) = (−(MgL/2) cos q tq − Vs tv) / J − (c (1 − s²) tv / w + s tc).
  struct Stage {
    double dq, dv;
    double dq_t[3], dv_t[3];
  };

  [[gnu::always_inline]] Stage derivative(double q, double v, double c, const double tq[3], const double tv[3],
                                          const double tc[3], double u) const {
    const SinCos sc = floor_sincos<N>(q);
    const double g = model_.gravity_torque, b = model_.viscous;
    const double s = std::tanh(v * inverse_width_), slope = (1.0 - s * s) * inverse_width_;
    Stage st;
    st.dq = v;
    st.dv = ((u - g * sc.sin) - b * v) * inverse_inertia_ - c * s;
    for (int i = 0; i < 3; ++i) {
      st.dq_t[i] = tv[i];
      st.dv_t[i] = (-(sc.cos * tq[i]) * g - tv[i] * b) * inverse_inertia_ - (c * (slope * tv[i]) + tc[i] * s);
    }
    return st;
  }

  void propagate(int j, double u) {
    double* x = x_[j];
    const double h = delta_;
    // RK4 on the state and on the tangent matrix ∂x/∂x0 (the identity at x); c and its tangent
    // row do not change (c' = 0).
    constexpr double identity[3][3] = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
    const Stage k1 = derivative(x[0], x[1], x[2], identity[0], identity[1], identity[2], u);
    double tq[3], tv[3];
    const auto advance = [&](const Stage& k, double step, double& q, double& v) {
      q = x[0] + step * k.dq;
      v = x[1] + step * k.dv;
      for (int i = 0; i < 3; ++i) {
        tq[i] = identity[0][i] + step * k.dq_t[i];
        tv[i] = identity[1][i] + step * k.dv_t[i];
      }
    };
    double q, v;
    advance(k1, 0.5 * h, q, v);
    const Stage k2 = derivative(q, v, x[2], tq, tv, identity[2], u);
    advance(k2, 0.5 * h, q, v);
    const Stage k3 = derivative(q, v, x[2], tq, tv, identity[2], u);
    advance(k3, h, q, v);
    const Stage k4 = derivative(q, v, x[2], tq, tv, identity[2], u);
    const double w = rk4_weight_;
    x[0] += w * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
    x[1] += w * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
    double f[3][3];
    for (int i = 0; i < 3; ++i) {
      f[0][i] = identity[0][i] + w * (k1.dq_t[i] + 2.0 * k2.dq_t[i] + 2.0 * k3.dq_t[i] + k4.dq_t[i]);
      f[1][i] = identity[1][i] + w * (k1.dv_t[i] + 2.0 * k2.dv_t[i] + 2.0 * k3.dv_t[i] + k4.dv_t[i]);
      f[2][i] = identity[2][i];
    }
    // P⁻ = F P Fᵀ + Q on the six distinct entries.
    double* p = p_[j];
    double fp[3][3];
    for (int i = 0; i < 3; ++i) {
      for (int l = 0; l < 3; ++l)
        fp[i][l] = f[i][0] * p[index(0, l)] + f[i][1] * p[index(1, l)] + f[i][2] * p[index(2, l)];
    }
    for (int i = 0; i < 3; ++i) {
      for (int l = i; l < 3; ++l)
        p[index(i, l)] = fp[i][0] * f[l][0] + fp[i][1] * f[l][1] + fp[i][2] * f[l][2] + q_[j][index(i, l)];
    }
  }

  PendulumFloorModel model_;
  double delta_, rk4_weight_, inverse_inertia_, inverse_width_;  // rk4_weight_ = δ / 6
  double r_[N], p0_[N][3] = {}, q_[N][6] = {};
  double x_[N][3], p_[N][6];
  double q_est_[N], qdot_est_[N], c_est_[N];
};

}  // namespace stobench
