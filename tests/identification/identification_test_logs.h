#pragma once
// What the identification tests' logs share: the input that excites the joint and the Stribeck
// joint whose friction they recover.

#include "identification/log_generator.h"
#include "stobench/plants/friction_joint.h"
#include "stobench/plants/stribeck_friction.h"

namespace stobench::testing {

/// 1 ms sampling, a multisine of 1 N m RMS from 0.25 to 1.5 Hz (identification/log_generator.h).
inline const MultisineInput<1> kIdentificationInput = schroeder_multisine<1>(1.0, 0.25, 6);

/// Stribeck friction whose Stribeck velocity (0.2 rad/s) is well inside the logged velocities
/// (max ~1.4 rad/s).
inline constexpr StribeckFriction kStribeckFriction{
    .coulomb = 0.25, .static_friction = 0.4, .stribeck_velocity = 0.2, .viscous = 0.2};

/// A joint of inertia 0.5 with that friction, no gravity and no offset.
inline FrictionJoint<StribeckFriction> stribeck_joint() {
  return {.inertia = 0.5, .gravity = 0.0, .offset = 0.0, .joint_friction = kStribeckFriction};
}

}  // namespace stobench::testing
