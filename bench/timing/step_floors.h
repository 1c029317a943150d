#pragma once
// Floors for the step-cost benchmarks: the same math as an estimator's step, written by hand as a
// minimal loop on plain doubles (no Eigen, no options, no discretization switch), so that the
// ratio estimator / floor measures what the library's abstractions cost. Each floor is a
// benchmark reference only; tests/bench/timing/step_floors_test.cc checks that it computes what the estimator
// computes (bit for bit where the operations are the same).
//
// The model is the paper's pendulum per coordinate (bench/timing/decoupled_pendulum_model.h):
//   f_j = (u_j − (M g L/2) sin q_j − Vs q̇_j) / J.

#include <cmath>

#include "bench/timing/decoupled_pendulum_model.h"
#include "stobench/estimators/portable_trig.h"
#include "stobench/estimators/types.h"

namespace stobench {

/// The super-twisting observer's scalar gains, δ and the injection filter's gain 1 − e^{−δ/τ}
/// (the paper's example: α = 20, λ = 17, δ = 1e-5 s, τ = 0.01 s).
struct SuperTwistingFloorGains {
  double alpha = 20.0;
  double lambda = 17.0;
  double delta = 1e-5;
  double filter_gain = -std::expm1(-1e-5 / 0.01);
};

/// Fields and the model shared by the three super-twisting floors. Without the model (f = 0)
/// the explicit floor is the floor of Levant's differentiator (estimators/levant_differentiator.h).
template <int N, bool kWithModel = true>
class SuperTwistingFloorState {
 public:
  static constexpr int kDim = N;

  SuperTwistingFloorState(SuperTwistingFloorGains g, const DecoupledPendulumModel<N>& m)
      : g_(g), inertia_(m.inertia()), gravity_torque_(m.gravity_torque()), viscous_(m.viscous()) {}

  void reset(const Estimate<N>& x0) {
    for (int j = 0; j < N; ++j) {
      z1_[j] = x0.q[j];
      z2_[j] = x0.qdot[j];
      dz1_[j] = dz2_[j] = phi_[j] = u_[j] = injection_[j] = 0.0;
    }
    stepped_ = false;
  }

  double q(int j) const { return z1_[j]; }
  double qdot(int j) const { return z2_[j]; }
  double injection(int j) const { return injection_[j]; }

 protected:
  /// f in two parts: the terms without q̇, u − (M g L/2) sin q, and then f itself, so that a
  /// step evaluating f at one q for several q̇ (the implicit iteration) computes sin q once.
  double torque(double q, double u) const { return u - gravity_torque_ * portable_sin(q); }
  double f_from_torque(double torque, double qdot) const { return (torque - viscous_ * qdot) / inertia_; }
  double f(double q, double qdot, double u) const {
    if constexpr (!kWithModel) return 0.0;
    return f_from_torque(torque(q, u), qdot);
  }

  static double sign(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

  /// Where a backward Euler step on the set-valued sign lands, and the injection α s it applies.
  struct Landing {
    double z1, z2, injection;
  };

  /// Backward Euler on the set-valued sign (Brogliato, Polyakov and Efimov, IEEE TAC 2020) from
  /// (z1_, z2_) with model term phi and the new sample y_next.
  Landing land(int j, double y_next, double phi) const {
    const double d = g_.delta;
    const double b = y_next - z1_[j] - d * z2_[j] - d * d * phi;
    const double level = g_.alpha * d * d;
    double s, z1;
    if (std::abs(b) <= level) {
      s = b / level;
      z1 = y_next;
    } else {
      s = sign(b);
      const double excess = std::abs(b) - level;
      const double r = 2.0 * excess / (d * g_.lambda + std::sqrt(d * d * g_.lambda * g_.lambda + 4.0 * excess));
      z1 = y_next - s * r * r;
    }
    return {z1, z2_[j] + d * (phi + g_.alpha * s), g_.alpha * s};
  }

  void filter(int j, double injection) { injection_[j] += g_.filter_gain * (injection - injection_[j]); }

  SuperTwistingFloorGains g_;
  double inertia_, gravity_torque_, viscous_;
  double z1_[N], z2_[N], dz1_[N], dz2_[N], phi_[N], u_[N], injection_[N];
  bool stepped_ = false;
};

/// The paper's explicit Euler form (9): the increment computed at t_k is applied at t_{k+1}.
template <int N, bool kWithModel = true>
class SuperTwistingExplicitFloor : public SuperTwistingFloorState<N, kWithModel> {
  using Base = SuperTwistingFloorState<N, kWithModel>;

 public:
  using Base::Base;

  void step(const Sample<N>& s) {
    const SuperTwistingFloorGains& g = this->g_;
    // The increment computed at t_{k-1} takes x̂ to t_k; then (9) at t_k:
    //   x̂1 += δ (x̂2 + λ |e|^{1/2} sign e),  x̂2 += δ (f + α sign e).
    // The model term in a loop of its own, which vectorizes (not unrolled first: at n = 2, once the
    // step is inlined in a loop over samples, g++ would unroll it and leave it scalar); the sign
    // keeps the second one scalar (an integer difference of comparisons, which SSE2 cannot convert
    // from the comparisons' 64-bit masks; the square root is one instruction under -fno-math-errno).
    double z2[N], phi[N];
#pragma GCC unroll 1
    for (int j = 0; j < N; ++j) {
      z2[j] = this->z2_[j] + this->dz2_[j];
      phi[j] = this->f(s.y[j], z2[j], s.u[j]);
    }
    for (int j = 0; j < N; ++j) {
      const double z1 = this->z1_[j] + this->dz1_[j];
      const double e = s.y[j] - z1;
      const double sg = Base::sign(e);
      this->z1_[j] = z1;
      this->z2_[j] = z2[j];
      this->dz1_[j] = g.delta * (z2[j] + g.lambda * std::sqrt(std::abs(e)) * sg);
      this->dz2_[j] = g.delta * (phi[j] + g.alpha * sg);
      this->filter(j, g.alpha * sg);
    }
  }
};

/// Semi-implicit: the model term at t_k, the injection backward Euler with y_{k+1}.
template <int N>
class SuperTwistingSemiImplicitFloor : public SuperTwistingFloorState<N> {
  using Base = SuperTwistingFloorState<N>;

 public:
  using Base::Base;

  void step(const Sample<N>& s) {
    // The landing branches; the model term, in a loop of its own (not unrolled first), vectorizes.
    if (this->stepped_) {
      for (int j = 0; j < N; ++j) {
        const typename Base::Landing next = this->land(j, s.y[j], this->phi_[j]);
        this->z1_[j] = next.z1;
        this->z2_[j] = next.z2;
        this->filter(j, next.injection);
      }
    }
#pragma GCC unroll 1
    for (int j = 0; j < N; ++j) this->phi_[j] = this->f(s.y[j], this->z2_[j], s.u[j]);
    this->stepped_ = true;
  }
};

/// Implicit: the model term at t_{k+1} too, by fixed-point iteration on x̂2(t_{k+1}) with the
/// observer's stopping rule (relative 1e-14, at most 50 iterations).
template <int N>
class SuperTwistingImplicitFloor : public SuperTwistingFloorState<N> {
  using Base = SuperTwistingFloorState<N>;

 public:
  using Base::Base;

  void step(const Sample<N>& s) {
    if (this->stepped_) {
      // Structure of arrays, and each iteration's model term in a loop of its own, which
      // vectorizes; the landing (a branch, a square root) stays scalar.
      double torque[N], previous[N], phi[N], z1[N], z2[N], injection[N];
#pragma GCC unroll 1
      for (int j = 0; j < N; ++j) {
        torque[j] = this->torque(s.y[j], this->u_[j]);
        previous[j] = this->z2_[j];
      }
      // Iteration 0 lands from x̂2(t_k); 1 to 50 from the previous landing, until two agree.
      for (int iteration = 0;; ++iteration) {
#pragma GCC unroll 1
        for (int j = 0; j < N; ++j) phi[j] = this->f_from_torque(torque[j], previous[j]);
        for (int j = 0; j < N; ++j) {
          const typename Base::Landing next = this->land(j, s.y[j], phi[j]);
          z1[j] = next.z1;
          z2[j] = next.z2;
          injection[j] = next.injection;
        }
        if (iteration == 50) break;
        bool converged = iteration > 0;
        for (int j = 0; j < N; ++j) converged &= std::abs(z2[j] - previous[j]) <= 1e-14 * (1.0 + std::abs(z2[j]));
        if (converged) break;
        for (int j = 0; j < N; ++j) previous[j] = z2[j];
      }
      for (int j = 0; j < N; ++j) {
        this->z1_[j] = z1[j];
        this->z2_[j] = z2[j];
        this->filter(j, injection[j]);
      }
    }
    for (int j = 0; j < N; ++j) this->u_[j] = s.u[j];
    this->stepped_ = true;
  }
};

/// Levant's differentiator: the explicit form (9) with f = 0.
template <int N>
using LevantFloor = SuperTwistingExplicitFloor<N, false>;

}  // namespace stobench
