#pragma once
// The values that flow between plants, sampling and estimators (see DESIGN.md).

#include <Eigen/Core>

namespace stobench {

/// Fixed-size vectors and matrices; the scalar T is double except where a model is evaluated on
/// autodiff scalars: Dual (dual_number.h) for the EKF's Jacobians, ceres::Jet for fitting.
template <int N, typename T = double>
using Vec = Eigen::Matrix<T, N, 1>;

template <int N, typename T = double>
using Mat = Eigen::Matrix<T, N, N>;

/// One measurement at time t: sampled position y (n coordinates) and the input u held over
/// [t, t + delta) (zero-order hold).
template <int N>
struct Sample {
  double t = 0.0;
  Vec<N> y = Vec<N>::Zero();
  Vec<N> u = Vec<N>::Zero();
};

/// An observer's estimate of the state x = (q, qdot) of model (2) at one time.
template <int N>
struct Estimate {
  Vec<N> q = Vec<N>::Zero();
  Vec<N> qdot = Vec<N>::Zero();
};

}  // namespace stobench
