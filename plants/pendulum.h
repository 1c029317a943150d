#pragma once
// The pendulum of the paper's example (Section 4):
//   θ̈ = τ/J − (M g L / (2J)) sin θ − (Vs/J) θ̇ − (Ps/J) sign(θ̇),
// i.e. model (1) with M(q) = J, C = 0, G(θ) = (M g L / 2) sin θ, P(θ̇) = Vs θ̇ + Ps sign(θ̇).

#include <cmath>
#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/portable_trig.h"
#include "stobench/estimators/types.h"
#include "stobench/plants/coulomb_viscous_friction.h"

namespace stobench {

struct Pendulum {
  static constexpr int kDim = 1;

  double mass = 0.2;                                                       ///< M [kg]
  double gravity = 9.81;                                                   ///< g [m/s²]
  double length = 0.3;                                                     ///< L [m]
  double inertia = 0.05;                                                   ///< J [kg m²]
  CoulombViscousFriction joint_friction{.coulomb = 0.25, .viscous = 0.2};  ///< Ps [N m], Vs [N m s]
  static constexpr double Pendulum::*kInertia = &Pendulum::inertia;        // a SingleJointPlant (mechanical_plant.h)

  /// The paper's values: M = 0.2, g = 9.81, L = 0.3, J = 0.05, Vs = 0.2, Ps = 0.25.
  static Pendulum paper() { return Pendulum{}; }

  void validate() const {
    require_non_negative(mass, "pendulum.mass");
    require_finite(gravity, "pendulum.gravity");
    require_non_negative(length, "pendulum.length");
    require_positive(inertia, "pendulum.inertia");
    joint_friction.validate();
  }

  template <typename T>
  Vec<1, T> gravity_forces(const Vec<1, T>& q) const {
    return Vec<1, T>((0.5 * mass * gravity * length) * portable_sin(q[0]));  // double times T: no zero tangent
  }

  /// Mass, length, inertia and friction levels multiplied by factor (model mismatch); g is kept.
  Pendulum perturbed(double factor) const {
    return {mass * factor, gravity, length * factor, inertia * factor, joint_friction.scaled(factor)};
  }

  nlohmann::json describe() const {
    return {{"plant", "pendulum"}, {"mass", mass},       {"gravity", gravity},
            {"length", length},    {"inertia", inertia}, {"friction", joint_friction.describe()}};
  }
};

}  // namespace stobench
