#pragma once
// K Monte Carlo replicates of a one-coordinate nominal model as one model of K decoupled
// coordinates, coordinate r being replicate r: an estimator built on it (bench/registry/
// estimator_set.h) steps K replicates of a grid point at once, one lane each, in the
// structure-of-arrays form its loops over coordinates already have (bench/study/cell_runner.cc
// batches replicates this way). Each lane computes what the estimator on the model alone computes
// from that replicate's samples, operation for operation: f of coordinate r is the model's f at
// replicate r's (q, q̇, u), and the estimators treat decoupled coordinates independently (the
// exceptions are listed at steps_lanes_independently in cell_runner.cc).

#include <utility>

#include "stobench/estimators/estimator.h"

namespace stobench {

template <NominalModel Model, int K>
requires(Model::kDim == 1 && K >= 1) class ReplicatedModel {
 public:
  static constexpr int kDim = K;
  static constexpr bool kDecoupled = true;  ///< f_r depends on replicate r only (estimators/estimator.h)

  explicit ReplicatedModel(Model model) : model_(std::move(model)) {}

  /// f(t, q, q̇, u) of each replicate; T is double or the EKF's dual number, as for Model.
  template <typename T>
  Vec<K, T> acceleration(double t, const Vec<K, T>& q, const Vec<K, T>& qdot, const Vec<K, T>& u) const {
    Vec<K, T> a;
    for (int r = 0; r < K; ++r) a[r] = model_.acceleration(t, Vec<1, T>(q[r]), Vec<1, T>(qdot[r]), Vec<1, T>(u[r]))[0];
    return a;
  }

  /// The replicated model's terms, for the checks an estimator makes of them (the EKF's smoothed sign).
  decltype(auto) terms() const requires requires(const Model& m) { m.terms(); }
  { return model_.terms(); }

 private:
  Model model_;
};

}  // namespace stobench
