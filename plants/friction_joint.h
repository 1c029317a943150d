#pragma once
// One joint with friction, the model that identification fits (identification/friction_identification.h):
//   J q̈ + P(q̇) + G sin q + c = u,
// model (1) with M = J, C = 0 and G(q) = G sin q + c: a gravity term (a link whose centre of mass
// makes the angle q with the vertical; G = m g l) and a constant offset c (an unmodelled bias,
// e.g. a cable or a torque sensor offset). With G = 0 it is a block on a surface; with
// FrictionLaw = CoulombViscousFriction, G = M g L / 2 and c = 0, the paper's pendulum.
// It is a MechanicalPlant, so the truth simulator runs it and PlantNominalModel observes it.

#include <cmath>
#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/portable_trig.h"
#include "stobench/estimators/types.h"

namespace stobench {

template <class FrictionLaw>
struct FrictionJoint {
  static constexpr int kDim = 1;

  double inertia = 1.0;  ///< J [kg m²] (or [kg] for a linear joint)
  double gravity = 0.0;  ///< G [N m], the amplitude of the gravity torque G sin q
  double offset = 0.0;   ///< c [N m]
  FrictionLaw joint_friction{};
  static constexpr double FrictionJoint::*kInertia =
      &FrictionJoint::inertia;  // a SingleJointPlant (mechanical_plant.h)

  void validate() const {
    require_positive(inertia, "joint.inertia");
    require_finite(gravity, "joint.gravity");
    require_finite(offset, "joint.offset");
    joint_friction.validate();
  }

  template <typename T>
  Vec<1, T> gravity_forces(const Vec<1, T>& q) const {
    return Vec<1, T>(T(gravity) * portable_sin(q[0]) + T(offset));
  }

  nlohmann::json describe() const {
    return {{"plant", "friction_joint"},
            {"inertia", inertia},
            {"gravity", gravity},
            {"offset", offset},
            {"friction", joint_friction.describe()}};
  }
};

}  // namespace stobench
