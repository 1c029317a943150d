#pragma once
// The classic stick-slip test rig: a mass m on a rough floor, pulled through a spring k whose
// far end moves at the constant velocity v_d (e.g. Armstrong-Hélouvry et al., Automatica 1994;
// Karnopp, ASME JDSMC 1985):
//   m q̈ + k q + P(q̇) = u + k (s0 + v_d t),
// i.e. model (1) with G(q) = k q and the known drive d(t) = k (s0 + v_d t) (mechanical_plant.h).
// With stiction Fs above the kinetic level Fc the motion is a limit cycle: stuck while the spring
// loads to Fs, then a slip that ends with the spring force at 2 Fc − Fs (the slip is half a swing
// of ω = √(k/m) about Fc/k). Its stick time is 2 (Fs − Fc) / (k v_d) and its slip lasts
// (2π − 2 atan(ω (Fs − Fc) / (k v_d))) / ω.

#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/types.h"
#include "stobench/plants/coulomb_viscous_friction.h"

namespace stobench {

template <class FrictionLaw>
struct BasicStickSlipRig {
  static constexpr int kDim = 1;

  double mass = 1.0;            ///< m [kg]
  double stiffness = 1.0;       ///< k [N/m] of the pulling spring
  double drive_velocity = 0.1;  ///< v_d [m/s] of the spring's far end
  double drive_start = 0.0;     ///< s0 [m]: the far end's position at t = 0
  FrictionLaw joint_friction{.coulomb = 1.0, .viscous = 0.0, .static_friction = 1.5};
  static constexpr double BasicStickSlipRig::*kInertia =
      &BasicStickSlipRig::mass;  // a SingleJointPlant (mechanical_plant.h)

  void validate() const {
    require_positive(mass, "stick_slip_rig.mass");
    require_positive(stiffness, "stick_slip_rig.stiffness");
    require_finite(drive_velocity, "stick_slip_rig.drive_velocity");
    require_finite(drive_start, "stick_slip_rig.drive_start");
    joint_friction.validate();
  }

  template <typename T>
  Vec<1, T> gravity_forces(const Vec<1, T>& q) const {
    return Vec<1, T>(T(stiffness) * q[0]);
  }
  /// d(t) = k (s0 + v_d t): the spring's pull, less its k q part in G(q).
  Vec<1> drive_forces(double t) const { return Vec<1>(stiffness * (drive_start + drive_velocity * t)); }

  BasicStickSlipRig perturbed(double factor) const {
    return {mass * factor, stiffness * factor, drive_velocity, drive_start, joint_friction.scaled(factor)};
  }

  nlohmann::json describe() const {
    return {{"plant", "stick_slip_rig"},  {"mass", mass},
            {"stiffness", stiffness},     {"drive_velocity", drive_velocity},
            {"drive_start", drive_start}, {"friction", joint_friction.describe()}};
  }
};

using StickSlipRig = BasicStickSlipRig<CoulombViscousFriction>;

}  // namespace stobench
