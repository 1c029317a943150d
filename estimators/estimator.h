#pragma once
// The common estimator interface, as a concept checked at compile time.
//
// Contract (every observer in estimators/ meets it):
//  - E::kDim is n, the number of coordinates; the state is (q, qdot) in R^n x R^n.
//  - reset(x0) sets the estimate at the first sample's time to x0.
//  - update(t_k, y_k) takes the measurement of sample k and returns the estimate of x(t_k) from
//    y_0..y_k and u_0..u_{k-1} (an explicit Euler observer such as the paper's (9) does not use
//    y_k for x̂(t_k); it is still the value a controller would use at t_k).
//  - propagate(u_k) takes the input held over [t_k, t_k + delta) (zero-order hold) and prepares
//    the estimate for the next sample. Splitting the step this way lets a controller be fed the
//    estimate: u_k may depend on update's result.
//  - step(s_k) is update(s_k.t, s_k.y) then propagate(s_k.u), returning x̂(t_k).
//    The sampling interval delta is a parameter of the estimator, fixed at construction.
//  - Steps allocate nothing and are non-virtual: callers hold the concrete type (templates), or
//    erase it once per run (bench/ holds the estimators of a run in a std::variant).
//  - update() never uses a sample with a NaN, ±Inf or wildly out-of-range coordinate: it skips
//    the correction and only predicts (estimators/measurement_screen.h has the policy), and
//    rejected_measurements() counts such samples since reset().
//  - name() is a stable identifier. Each estimator's parameters are readable through accessors
//    (gains(), parameters(), delta(), model()); the bench writes them as JSON
//    (bench/registry/estimator_params.h), so the observers need nothing but Eigen.
//  - update(), propagate() and step() are noexcept: a real-time loop can call them.
//  - Bad parameters throw std::invalid_argument at construction, with a message.

#include <concepts>
#include <string_view>

#include "stobench/estimators/measurement_screen.h"
#include "stobench/estimators/types.h"

namespace stobench {

template <class E>
concept Estimator = requires(E e, const E ce, const Sample<E::kDim>& s, const Estimate<E::kDim>& x0) {
  { E::kDim } -> std::convertible_to<int>;
  e.reset(x0);
  { e.update(s.t, s.y) }
  noexcept->std::same_as<const Estimate<E::kDim>&>;
  { e.propagate(s.u) }
  noexcept;
  { e.step(s) }
  noexcept->std::same_as<const Estimate<E::kDim>&>;
  { ce.estimate() } -> std::same_as<const Estimate<E::kDim>&>;
  { ce.rejected_measurements() } -> std::convertible_to<long>;
  { ce.name() } -> std::convertible_to<std::string_view>;
};

/// Gives an estimator its step() from its update() and propagate() (CRTP, so nothing is virtual).
template <class Derived, int N>
class StepsBySample {
 public:
  const Estimate<N>& step(const Sample<N>& s) noexcept {
    auto& self = static_cast<Derived&>(*this);
    self.update(s.t, s.y);
    self.propagate(s.u);
    return self.estimate();
  }
};

/// The model an observer knows: the nominal part f(t, q, qdot, u) of model (2), returning the
/// acceleration it predicts: a user's own model needs nothing else. plants/nominal_model.h builds
/// one from a plant (and describes it as JSON for the bench).
template <class M>
concept NominalModel = requires(const M m, double t, const Vec<M::kDim>& v) {
  { M::kDim } -> std::convertible_to<int>;
  { m.acceleration(t, v, v, v) } -> std::convertible_to<Vec<M::kDim>>;
};

/// A nominal model whose coordinates are decoupled: f_j depends on t, q_j, q̇_j and u_j only (n
/// uncoupled joints; every model of one coordinate). It declares
///   static constexpr bool kDecoupled = true;
/// and the EKF (extended_kalman_filter.h) keeps one covariance block per coordinate.
template <class M>
concept DecoupledModel = NominalModel<M> && requires {
  requires M::kDecoupled;
};

}  // namespace stobench
