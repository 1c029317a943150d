#pragma once
// Model-free steady-state Kalman filter on a kinematic model, coordinate by coordinate: what a
// user with no model of the plant would use (Bar-Shalom, Li and Kirubarajan, "Estimation with
// Applications to Tracking and Navigation", Wiley 2001, §6.2 and §6.3).
//   kOrder = 2, constant velocity:     state (q, q̇),    white acceleration of density q_w;
//   kOrder = 3, constant acceleration: state (q, q̇, q̈), white jerk of density q_w.
// Discrete model (exact discretization of the chain of integrators):
//   x_{k+1} = F x_k + w_k,  F_ij = δ^{j−i} / (j−i)!,
//   Q_ij = q_w δ^{2m−1−i−j} / ((m−1−i)! (m−1−j)! (2m−1−i−j)),  m = kOrder
//   (for m = 2: Q = q_w [[δ³/3, δ²/2], [δ²/2, δ]], eq. (6.2.2-12));
//   y_k = H x_k + v_k,  H = [1 0 …],  v_k ~ N(0, r).
// The gain is the steady-state one, K = X Hᵀ (H X Hᵀ + r)⁻¹, with X the prior covariance solving
// the discrete algebraic Riccati equation (estimators/discrete_riccati.h), precomputed at
// construction; a step is then x̂ = x̂⁻ + K (y − x̂1⁻) (update) and x̂⁻ = F x̂ (propagate).
// The input u is ignored: the filter knows no model.

#include <array>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>

#include "stobench/estimators/discrete_riccati.h"
#include "stobench/estimators/estimator.h"
#include "stobench/estimators/json_vector.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {

template <int N, int kOrder = 2>
class KalmanFilter : public StepsBySample<KalmanFilter<N, kOrder>, N> {
  static_assert(kOrder == 2 || kOrder == 3, "KalmanFilter: constant velocity (2) or constant acceleration (3)");

 public:
  static constexpr int kDim = N;
  using V = Vec<N>;
  using Kinematic = Vec<kOrder>;
  using KinematicMatrix = Mat<kOrder>;

  struct Params {
    V noise_density;         ///< q_w: white acceleration (order 2) or jerk (order 3) density
    V measurement_variance;  ///< r [position²]
  };

  KalmanFilter(Params params, double delta) : params_(std::move(params)), delta_(delta) {
    require_positive(params_.noise_density, std::string(kind()) + ".noise_density");
    require_positive(params_.measurement_variance, std::string(kind()) + ".measurement_variance");
    require_positive(delta_, std::string(kind()) + ".delta");
    f_ = transition_matrix(delta_);
    const Eigen::Matrix<double, 1, kOrder> h = Eigen::Matrix<double, 1, kOrder>::Unit(0);
    for (int j = 0; j < N; ++j) {
      const KinematicMatrix q = process_noise(params_.noise_density[j], delta_);
      const Eigen::Matrix<double, 1, 1> r(params_.measurement_variance[j]);
      prior_[j] = solve_filter_dare<kOrder, 1>(f_, h, q, r);
      gain_[j] = prior_[j].col(0) / (prior_[j](0, 0) + r(0, 0));
      posterior_[j] = prior_[j] - gain_[j] * prior_[j].row(0);
    }
  }

  static KinematicMatrix transition_matrix(double delta) {
    KinematicMatrix f = KinematicMatrix::Zero();
    for (int i = 0; i < kOrder; ++i)
      for (int j = i; j < kOrder; ++j) f(i, j) = std::pow(delta, j - i) / factorial(j - i);
    return f;
  }

  static KinematicMatrix process_noise(double density, double delta) {
    KinematicMatrix q;
    for (int i = 0; i < kOrder; ++i) {
      for (int j = 0; j < kOrder; ++j) {
        const int p = 2 * kOrder - 1 - i - j;
        q(i, j) = density * std::pow(delta, p) / (factorial(kOrder - 1 - i) * factorial(kOrder - 1 - j) * p);
      }
    }
    return q;
  }

  void reset(const Estimate<N>& x0) {
    for (int j = 0; j < N; ++j) {
      x_[j].setZero();
      x_[j][0] = x0.q[j];
      x_[j][1] = x0.qdot[j];
    }
    screen_.clear();
    publish();
  }

  /// A rejected sample (measurement_screen.h) skips the measurement update: x̂ = x̂⁻. The gain
  /// stays the steady-state one (a time-varying filter would let P grow over the gap).
  const Estimate<N>& update(double /*t*/, const V& y) {
    if (screen_.accepts(y)) {
      // x̂ = x̂⁻ + K (y − H x̂⁻)
      for (int j = 0; j < N; ++j) x_[j] += gain_[j] * (y[j] - x_[j][0]);
    }
    publish();
    return estimate_;
  }

  void propagate(const V& /*u*/) {
    // x̂⁻ = F x̂
    for (int j = 0; j < N; ++j) x_[j] = f_ * x_[j];
  }

  const Estimate<N>& estimate() const { return estimate_; }
  long rejected_measurements() const { return screen_.rejected(); }
  std::string_view name() const { return kind(); }
  static constexpr std::string_view kind() { return kOrder == 2 ? "kalman" : "kalman_ca"; }

  /// Steady-state gain, prior (DARE solution) and posterior covariance of coordinate j.
  const Kinematic& gain(int j) const { return gain_[j]; }
  const KinematicMatrix& prior_covariance(int j) const { return prior_[j]; }
  const KinematicMatrix& posterior_covariance(int j) const { return posterior_[j]; }

  nlohmann::json params() const {
    nlohmann::json gains = nlohmann::json::array();
    for (int j = 0; j < N; ++j) gains.push_back(to_json_array(gain_[j]));
    return {{"noise_density", to_json_array(params_.noise_density)},
            {"measurement_variance", to_json_array(params_.measurement_variance)},
            {"delta", delta_},
            {"kinematic_model", kOrder == 2 ? "constant_velocity" : "constant_acceleration"},
            {"steady_state_gain", gains}};
  }

 private:
  static double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

  void publish() {
    for (int j = 0; j < N; ++j) {
      estimate_.q[j] = x_[j][0];
      estimate_.qdot[j] = x_[j][1];
    }
  }

  Params params_;
  double delta_;
  KinematicMatrix f_;
  std::array<Kinematic, N> gain_{};
  std::array<KinematicMatrix, N> prior_{};
  std::array<KinematicMatrix, N> posterior_{};
  std::array<Kinematic, N> x_{};
  Estimate<N> estimate_{};
  MeasurementScreen screen_;
};

}  // namespace stobench
