#pragma once
// A mechanical plant in the form of the paper's model (1):
//   M(q) q̈ + C(q, q̇) q̇ + P(q̇) + G(q) = τ,
// i.e. model (2), q̈ = f(t, q, q̇, u) + ξ(t, q, q̇), with f = −M⁻¹(C q̇ + G − u) and the friction
// P in ξ = −M⁻¹ P. A plant is a const description; the state lives in the simulator.
// Each joint j has its own friction law, friction(j), of a type with static_level(),
// sliding_force(v, direction), viscous_force(v), dry_force(v) and force(v)
// (see coulomb_viscous_friction.h).

#include <Eigen/Cholesky>
#include <concepts>
#include <nlohmann/json.hpp>
#include <type_traits>
#include <utility>

#include "estimators/types.h"

namespace stobench {

template <class P>
concept MechanicalPlant = requires(const P p, const Vec<P::kDim>& q, int j) {
  { P::kDim } -> std::convertible_to<int>;
  { p.mass_matrix(q) } -> std::convertible_to<Mat<P::kDim>>;
  { p.coriolis_forces(q, q) } -> std::convertible_to<Vec<P::kDim>>;  // C(q, q̇) q̇
  { p.gravity_forces(q) } -> std::convertible_to<Vec<P::kDim>>;      // G(q)
  { p.friction(j).static_level() } -> std::convertible_to<double>;
  { p.friction(j).sliding_force(1.0, 1) } -> std::convertible_to<double>;
  { p.friction(j).force(1.0) } -> std::convertible_to<double>;
  { p.describe() } -> std::same_as<nlohmann::json>;
};

/// The friction law type of a plant's joints.
template <class Plant>
using FrictionOf = std::remove_cvref_t<decltype(std::declval<const Plant&>().friction(0))>;

/// A friction law with internal state (LuGre's bristle): kStates > 0, state_rate(v, z) and
/// force(v, z). The truth simulator integrates its state; static laws have none.
template <class F>
concept DynamicFriction = requires(const F f, double v) {
  requires F::kStates >
  0;
  { f.state_rate(v, v) } -> std::convertible_to<double>;
  { f.force(v, v) } -> std::convertible_to<double>;
  { f.stiffness_rate(v) } -> std::convertible_to<double>;
};

/// A plant driven by a known time-dependent generalized force d(t) on the right of model (1)
/// (the moving end of the stick-slip rig's spring): M q̈ + C q̇ + P + G = τ + d(t).
template <class Plant>
concept DrivenPlant = requires(const Plant p, double t) {
  { p.drive_forces(t) } -> std::convertible_to<Vec<Plant::kDim>>;
};

/// d(t) for a driven plant, zero otherwise.
template <class Plant>
Vec<Plant::kDim> drive_forces_of(const Plant& plant, double t) {
  if constexpr (DrivenPlant<Plant>) {
    return plant.drive_forces(t);
  } else {
    return Vec<Plant::kDim>::Zero();
  }
}

/// Solves M x = b for the plant's inertia matrix (a division when n = 1; allocation-free).
template <int N, typename T>
Vec<N, T> solve_inertia(const Mat<N, T>& m, const Vec<N, T>& b) {
  if constexpr (N == 1) {
    return Vec<N, T>(b[0] / m(0, 0));
  } else {
    return m.llt().solve(b);
  }
}

}  // namespace stobench
