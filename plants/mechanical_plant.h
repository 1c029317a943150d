#pragma once
// A mechanical plant in the form of the paper's model (1):
//   M(q) q̈ + C(q, q̇) q̇ + P(q̇) + G(q) = τ,
// i.e. model (2), q̈ = f(t, q, q̇, u) + ξ(t, q, q̇), with f = −M⁻¹(C q̇ + G − u) and the friction
// P in ξ = −M⁻¹ P. A plant is a const description; the state lives in the simulator.
// Each joint j has its own friction law, friction_of(plant, j), of a type with static_level(),
// sliding_force(v, direction), viscous_force(v), dry_force(v) and force(v)
// (see coulomb_viscous_friction.h).
//
// Users of a plant reach M, C q̇ and the friction through the free functions mass_matrix(),
// coriolis_forces() and friction_of() below, never through members: a plant of one coordinate
// (SingleJointPlant) then only names its inertia and its G(q), and keeps being an aggregate that
// scenarios and tests build with designated initializers.

#include <Eigen/Cholesky>
#include <concepts>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <type_traits>
#include <utility>

#include "stobench/estimators/types.h"

namespace stobench {

/// A plant of one coordinate with a constant inertia M = plant.*P::kInertia (J, or the mass m of
/// a linear joint), no Coriolis term and one friction law, the member joint_friction. It declares
///   static constexpr int kDim = 1;
///   static constexpr double Plant::*kInertia = &Plant::inertia;   // or &Plant::mass
/// and its G(q); mass_matrix(), coriolis_forces() and friction_of() do the rest.
template <class P>
concept SingleJointPlant = P::kDim == 1 &&
                           std::is_member_object_pointer_v<decltype(P::kInertia)>&& requires(const P p) {
  { p.*P::kInertia } -> std::convertible_to<double>;
  p.joint_friction.static_level();
};

/// M(q) of model (1), on double or on an autodiff scalar T.
template <class Plant, typename T>
Mat<Plant::kDim, T> mass_matrix(const Plant& plant, const Vec<Plant::kDim, T>& q) {
  if constexpr (SingleJointPlant<Plant>) {
    return Mat<1, T>(T(plant.*Plant::kInertia));
  } else {
    return plant.mass_matrix(q);
  }
}

/// C(q, q̇) q̇ of model (1), on double or on an autodiff scalar T.
template <class Plant, typename T>
Vec<Plant::kDim, T> coriolis_forces(const Plant& plant, const Vec<Plant::kDim, T>& q, const Vec<Plant::kDim, T>& qdot) {
  if constexpr (SingleJointPlant<Plant>) {
    return Vec<1, T>::Zero();
  } else {
    return plant.coriolis_forces(q, qdot);
  }
}

/// The friction law of joint j: the one law of a single-joint plant, element j of the plant's
/// array joint_friction otherwise. Const for a const plant, writable for a writable one.
template <class Plant>
auto& friction_of(Plant& plant, int j) {
  if constexpr (std::remove_const_t<Plant>::kDim == 1 && requires { plant.joint_friction.static_level(); }) {
    return plant.joint_friction;
  } else {
    return plant.joint_friction[static_cast<std::size_t>(j)];
  }
}

template <class P>
concept MechanicalPlant = requires(const P p, const Vec<P::kDim>& q, int j) {
  { P::kDim } -> std::convertible_to<int>;
  { mass_matrix(p, q) } -> std::convertible_to<Mat<P::kDim>>;
  { coriolis_forces(p, q, q) } -> std::convertible_to<Vec<P::kDim>>;  // C(q, q̇) q̇
  { p.gravity_forces(q) } -> std::convertible_to<Vec<P::kDim>>;       // G(q)
  { friction_of(p, j).static_level() } -> std::convertible_to<double>;
  { friction_of(p, j).sliding_force(1.0, 1) } -> std::convertible_to<double>;
  { friction_of(p, j).force(1.0) } -> std::convertible_to<double>;
  { p.describe() } -> std::same_as<nlohmann::json>;
};

/// The friction law type of a plant's joints.
template <class Plant>
using FrictionOf = std::remove_cvref_t<decltype(friction_of(std::declval<const Plant&>(), 0))>;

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
