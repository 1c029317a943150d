#pragma once
// A benchmark-only nominal model of dimension n: n copies of the paper's pendulum (Section 4),
// uncoupled, each with the observer's model of the paper's example,
//   f_j = u_j/J − (M g L / (2J)) sin q_j − (Vs/J) q̇_j,
// so that the cost of an n-coordinate step can be measured with the same physics as n = 1
// (PlantNominalModel<Pendulum> with gravity and viscous friction computes the same f for n = 1).
// Written directly as a NominalModel: a diagonal inertia needs no Cholesky solve.

#include <nlohmann/json.hpp>

#include "stobench/estimators/estimator.h"
#include "stobench/estimators/portable_trig.h"
#include "stobench/estimators/types.h"
#include "stobench/plants/pendulum.h"

namespace stobench {

template <int N>
class DecoupledPendulumModel {
 public:
  static constexpr int kDim = N;
  static constexpr bool kDecoupled = true;  ///< f_j depends on coordinate j only (estimators/estimator.h)
  using V = Vec<N>;

  explicit DecoupledPendulumModel(const Pendulum& p = Pendulum::paper())
      : inertia_(p.inertia), gravity_torque_(0.5 * p.mass * p.gravity * p.length), viscous_(p.joint_friction.viscous) {}

  /// The order of operations is PlantNominalModel's (u − G, − viscous, then ÷ J), so the floors
  /// in bench/timing/step_floors.h reproduce it bit for bit. T is double, or a dual number for the EKF's
  /// Jacobian (estimators/portable_trig.h: portable_sin on doubles, the dual number's own sin on it).
  template <typename T>
  Vec<N, T> acceleration(double /*t*/, const Vec<N, T>& q, const Vec<N, T>& qdot, const Vec<N, T>& u) const {
    const auto term = [&](int j) {
      return (u[j] - gravity_torque_ * portable_sin(q[j]) - viscous_ * qdot[j]) / inertia_;
    };
    Vec<N, T> a;
    if constexpr (N == 2) {
      // g++ unrolls a loop of two sines completely before it vectorizes, and leaves them scalar;
      // kept a loop, it runs as one iteration on SSE2 pairs, as the floors' model loops do. At
      // n = 6 and 12 the loop vectorizes as it is and is unrolled afterwards, which the pragma
      // would forbid (more instructions per step, callgrind).
#pragma GCC unroll 1
      for (int j = 0; j < N; ++j) a[j] = term(j);
    } else {
      for (int j = 0; j < N; ++j) a[j] = term(j);
    }
    return a;
  }

  double inertia() const { return inertia_; }
  double gravity_torque() const { return gravity_torque_; }
  double viscous() const { return viscous_; }

  nlohmann::json describe() const {
    return {{"model", "decoupled_pendulums"},
            {"n", N},
            {"inertia", inertia_},
            {"gravity_torque", gravity_torque_},
            {"viscous", viscous_}};
  }

 private:
  double inertia_;
  double gravity_torque_;  ///< M g L / 2
  double viscous_;         ///< Vs
};

}  // namespace stobench
