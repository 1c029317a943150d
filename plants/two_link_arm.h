#pragma once
// A two-link planar arm in a vertical plane with joint friction (Spong, Hutchinson and
// Vidyasagar, "Robot Modeling and Control", 2006, Chapter 7), model (1) with n = 2:
//   M(q) = [ m1 lc1² + m2 (l1² + lc2² + 2 l1 lc2 cos q2) + I1 + I2,   m2 (lc2² + l1 lc2 cos q2) + I2 ]
//          [ m2 (lc2² + l1 lc2 cos q2) + I2,                          m2 lc2² + I2                 ]
//   C(q, q̇) = [ h q̇2,  h (q̇1 + q̇2) ]     with h = −m2 l1 lc2 sin q2 (Christoffel symbols,
//             [ −h q̇1,  0          ]      so Ṁ − 2C is skew-symmetric)
//   G(q) = [ (m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2),  m2 lc2 g cos(q1 + q2) ]
// q1 is measured from the horizontal, q2 relative to link 1; each joint has its own friction law.

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/portable_trig.h"
#include "stobench/estimators/types.h"
#include "stobench/plants/coulomb_viscous_friction.h"

namespace stobench {

template <class FrictionLaw>
struct BasicTwoLinkArm {
  static constexpr int kDim = 2;
  using Friction = FrictionLaw;

  double mass1 = 1.0;            ///< m1 [kg]
  double mass2 = 1.0;            ///< m2 [kg]
  double length1 = 1.0;          ///< l1 [m]
  double length2 = 1.0;          ///< l2 [m] (kinematics only)
  double center1 = 0.5;          ///< lc1 [m], joint 1 to link 1's centre of mass
  double center2 = 0.5;          ///< lc2 [m]
  double inertia1 = 1.0 / 12.0;  ///< I1 [kg m²] about link 1's centre of mass
  double inertia2 = 1.0 / 12.0;  ///< I2 [kg m²]
  double gravity = 9.81;         ///< g [m/s²]
  std::array<Friction, 2> joint_friction{Friction{.coulomb = 0.5, .viscous = 0.1},
                                         Friction{.coulomb = 0.3, .viscous = 0.05}};

  void validate() const {
    require_positive(mass1, "two_link_arm.mass1");
    require_positive(mass2, "two_link_arm.mass2");
    require_positive(length1, "two_link_arm.length1");
    require_positive(length2, "two_link_arm.length2");
    require_non_negative(center1, "two_link_arm.center1");
    require_non_negative(center2, "two_link_arm.center2");
    require_positive(inertia1, "two_link_arm.inertia1");
    require_positive(inertia2, "two_link_arm.inertia2");
    require_finite(gravity, "two_link_arm.gravity");
    for (const Friction& f : joint_friction) f.validate();
  }

  template <typename T>
  Mat<2, T> mass_matrix(const Vec<2, T>& q) const {
    const T c2 = portable_cos(q[1]);
    const T m22 = T(mass2 * center2 * center2 + inertia2);
    const T m12 = m22 + T(mass2 * length1 * center2) * c2;
    const T m11 = T(mass1 * center1 * center1 + mass2 * length1 * length1 + inertia1) + m22 +
                  T(2.0 * mass2 * length1 * center2) * c2;
    Mat<2, T> m;
    m << m11, m12, m12, m22;
    return m;
  }

  /// C(q, q̇) from the Christoffel symbols of M (the form in which Ṁ − 2C is skew).
  template <typename T>
  Mat<2, T> coriolis_matrix(const Vec<2, T>& q, const Vec<2, T>& qdot) const {
    const T h = T(-mass2 * length1 * center2) * portable_sin(q[1]);
    Mat<2, T> c;
    c << h * qdot[1], h * (qdot[0] + qdot[1]), -h * qdot[0], T(0);
    return c;
  }

  /// C(q, q̇) q̇ = [h (2 q̇1 q̇2 + q̇2²), −h q̇1²].
  template <typename T>
  Vec<2, T> coriolis_forces(const Vec<2, T>& q, const Vec<2, T>& qdot) const {
    const T h = T(-mass2 * length1 * center2) * portable_sin(q[1]);
    return Vec<2, T>(h * (T(2) * qdot[0] * qdot[1] + qdot[1] * qdot[1]), -h * qdot[0] * qdot[0]);
  }

  template <typename T>
  Vec<2, T> gravity_forces(const Vec<2, T>& q) const {
    const T g12 = T(mass2 * center2 * gravity) * portable_cos(q[0] + q[1]);
    return Vec<2, T>(T((mass1 * center1 + mass2 * length1) * gravity) * portable_cos(q[0]) + g12, g12);
  }

  /// The potential energy whose gradient is G(q) (zero with both links horizontal).
  double potential_energy(const Vec<2>& q) const {
    return (mass1 * center1 + mass2 * length1) * gravity * portable_sin(q[0]) +
           mass2 * center2 * gravity * portable_sin(q[0] + q[1]);
  }

  BasicTwoLinkArm perturbed(double factor) const {
    BasicTwoLinkArm p = *this;
    p.mass1 *= factor;
    p.mass2 *= factor;
    p.inertia1 *= factor;
    p.inertia2 *= factor;
    for (Friction& f : p.joint_friction) f = f.scaled(factor);
    return p;
  }

  nlohmann::json describe() const {
    return {{"plant", "two_link_arm"},
            {"mass1", mass1},
            {"mass2", mass2},
            {"length1", length1},
            {"length2", length2},
            {"center1", center1},
            {"center2", center2},
            {"inertia1", inertia1},
            {"inertia2", inertia2},
            {"gravity", gravity},
            {"friction", {joint_friction[0].describe(), joint_friction[1].describe()}}};
  }
};

using TwoLinkArm = BasicTwoLinkArm<CoulombViscousFriction>;

}  // namespace stobench
