#pragma once
// K Monte Carlo replicates of the scalar 2-state EKF (bench/timing/step_floor_ekf.h) stepped
// together in structure-of-arrays form: one array of K doubles per state and covariance entry,
// one loop over the replicates per operation (the update, then the propagation), so that the
// compiler can step several replicates in one vector register. The replicates of a grid point
// share the truth and the input u; each has its own measurement noise, so its own y.
//
// The math is the floor's, operation for operation (the same Joseph update, the same RK4 on the
// state and its tangents, the same P⁻ = F P Fᵀ + Q on the three distinct entries), except the
// sine: the floor calls glibc's sin and cos, which no compiler vectorizes; here it is
// portable_sincos (estimators/portable_trig.h: branch-free, always inlined, within 1 ulp), one
// reduction for both. tests/bench/timing/replicate_batch_ekf_test.cc checks each replicate
// against the floor run on its own samples, and K replicates against K runs at K = 1.
//
// Per replicate, with f(q, v) = (u − (M g L/2) sin q − Vs v) / J:
//   update:    K = P⁻ Hᵀ / (p11 + r), x += K (y − q), P⁺ = (I − K H) P⁻ (I − K H)ᵀ + r K Kᵀ;
//   propagate: x⁻ = RK4(x, u, δ), F = ∂RK4/∂x, P⁻ = F P⁺ Fᵀ + Q, Q = q_v [[δ³/3, δ²/2], [δ²/2, δ]].

#include "bench/timing/step_floors_linear.h"
#include "stobench/estimators/extended_kalman_filter.h"
#include "stobench/estimators/portable_trig.h"

namespace stobench {

template <int K>
class EkfReplicateBatch {
 public:
  static constexpr int kDim = K;  ///< one "coordinate" per replicate: Sample<K>::y[r] is replicate r's

  /// params, delta and the model of the one-coordinate filter every replicate runs.
  EkfReplicateBatch(const EkfParams<1>& params, double delta, const DecoupledPendulumModel<1>& m)
      : model_(m),
        delta_(delta),
        inverse_inertia_(1.0 / m.inertia()),
        r_(params.measurement_variance[0]),
        p0_11_(params.initial_position_variance[0]),
        p0_22_(params.initial_velocity_variance[0]),
        q11_(params.acceleration_density[0] * delta * delta * delta / 3.0),
        q12_(params.acceleration_density[0] * delta * delta / 2.0),
        q22_(params.acceleration_density[0] * delta) {}

  /// Replicate r starts at (x0.q[r], x0.qdot[r]) with the prior covariance P0.
  void reset(const Estimate<K>& x0) {
    for (int r = 0; r < K; ++r) {
      q_[r] = x0.q[r];
      v_[r] = x0.qdot[r];
      p11_[r] = p0_11_;
      p12_[r] = 0.0;
      p22_[r] = p0_22_;
    }
  }

  /// One step of every replicate: s.y[r] is replicate r's measurement, s.u[r] its input.
  void step(const Sample<K>& s) {
    for (int r = 0; r < K; ++r) update(r, s.y[r]);
    for (int r = 0; r < K; ++r) propagate(r, s.u[r]);
  }

  /// The posterior estimate of replicate r after the last step.
  double q(int r) const { return q_est_[r]; }
  double qdot(int r) const { return qdot_est_[r]; }

 private:
  [[gnu::always_inline]] void update(int r, double y) {
    const double inverse_s = 1.0 / (p11_[r] + r_);
    const double k1 = p11_[r] * inverse_s, k2 = p12_[r] * inverse_s;
    const double e = y - q_[r];
    q_[r] += k1 * e;
    v_[r] += k2 * e;
    // Joseph form with I − K H = [[1 − k1, 0], [−k2, 1]].
    const double a = 1.0 - k1;
    const double p11 = a * a * p11_[r] + r_ * k1 * k1;
    const double p12 = a * (p12_[r] - k2 * p11_[r]) + r_ * k1 * k2;
    const double p22 = p22_[r] - 2.0 * k2 * p12_[r] + k2 * k2 * p11_[r] + r_ * k2 * k2;
    p11_[r] = p11;
    p12_[r] = p12;
    p22_[r] = p22;
    q_est_[r] = q_[r];
    qdot_est_[r] = v_[r];
  }

  /// The state derivative (q̇, f) and its tangents, as the floor's Stage.
  struct Stage {
    double dq, dv;
    double dq_t[2], dv_t[2];
  };

  [[gnu::always_inline]] Stage derivative(double q, double v, const double tq[2], const double tv[2], double u) const {
    const SinCos sc = portable_sincos(q);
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

  [[gnu::always_inline]] void propagate(int r, double u) {
    const double h = delta_;
    const double x0 = q_[r], x1 = v_[r];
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
    const double w = h / 6.0;
    q_[r] = x0 + w * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
    v_[r] = x1 + w * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
    double f[2][2];
    for (int i = 0; i < 2; ++i) {
      f[0][i] = t_identity_q[i] + w * (k1.dq_t[i] + 2.0 * k2.dq_t[i] + 2.0 * k3.dq_t[i] + k4.dq_t[i]);
      f[1][i] = t_identity_v[i] + w * (k1.dv_t[i] + 2.0 * k2.dv_t[i] + 2.0 * k3.dv_t[i] + k4.dv_t[i]);
    }
    const double p11 = p11_[r], p12 = p12_[r], p22 = p22_[r];
    const double fp00 = f[0][0] * p11 + f[0][1] * p12, fp01 = f[0][0] * p12 + f[0][1] * p22;
    const double fp10 = f[1][0] * p11 + f[1][1] * p12, fp11 = f[1][0] * p12 + f[1][1] * p22;
    p11_[r] = fp00 * f[0][0] + fp01 * f[0][1] + q11_;
    p12_[r] = fp00 * f[1][0] + fp01 * f[1][1] + q12_;
    p22_[r] = fp10 * f[1][0] + fp11 * f[1][1] + q22_;
  }

  PendulumFloorModel model_;
  double delta_, inverse_inertia_;
  double r_, p0_11_, p0_22_, q11_, q12_, q22_;
  double q_[K], v_[K], p11_[K], p12_[K], p22_[K];
  double q_est_[K], qdot_est_[K];
};

}  // namespace stobench
