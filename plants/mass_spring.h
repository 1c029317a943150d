#pragma once
// A mass on a spring to ground with joint friction: m q̈ + k q + P(q̇) = u.
// With k = 0 it is the Coulomb block of the stick-slip tests; with k > 0 and dry friction the
// stick-slip oscillator (den Hartog, Trans. ASME 1931: each half cycle of a Coulomb oscillator
// lasts π √(m/k) and loses 2 Fc / k of amplitude); with no friction, the linear oscillator whose
// analytic solution checks the truth integrator. The friction law is a template parameter
// (Coulomb-viscous, Stribeck, LuGre, ...); MassSpring keeps the Coulomb-viscous default.

#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/types.h"
#include "stobench/plants/coulomb_viscous_friction.h"

namespace stobench {

template <class FrictionLaw>
struct BasicMassSpring {
  static constexpr int kDim = 1;

  double mass = 1.0;       ///< m [kg]
  double stiffness = 0.0;  ///< k [N/m], the spring to ground (an "elasticity term" of the paper)
  FrictionLaw joint_friction{};
  static constexpr double BasicMassSpring::*kInertia =
      &BasicMassSpring::mass;  // a SingleJointPlant (mechanical_plant.h)

  void validate() const {
    require_positive(mass, "mass_spring.mass");
    require_non_negative(stiffness, "mass_spring.stiffness");
    joint_friction.validate();
  }

  /// The spring plays the part of G(q) in model (1).
  template <typename T>
  Vec<1, T> gravity_forces(const Vec<1, T>& q) const {
    return Vec<1, T>(T(stiffness) * q[0]);
  }

  /// Mass, stiffness and friction levels multiplied by factor (model mismatch).
  BasicMassSpring perturbed(double factor) const {
    return {mass * factor, stiffness * factor, joint_friction.scaled(factor)};
  }

  nlohmann::json describe() const {
    return {
        {"plant", "mass_spring"}, {"mass", mass}, {"stiffness", stiffness}, {"friction", joint_friction.describe()}};
  }
};

using MassSpring = BasicMassSpring<CoulombViscousFriction>;

}  // namespace stobench
