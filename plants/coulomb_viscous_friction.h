#pragma once
// Viscous + Coulomb friction on one joint: P(v) = Fc sign(v) + b v, the friction force that
// opposes the motion in model (1), optionally with stiction: at rest the contact holds up to
// Fs >= Fc (the classic static + kinetic Coulomb model, e.g. Armstrong-Hélouvry et al.,
// Automatica 1994), which makes the driven mass of the stick-slip rig stick and slip.
//
// The friction-law pattern (every law in plants/ follows it): a struct templated on the
// parameter scalar P (double to simulate, ceres::Jet to fit), whose force functions are templated
// on the velocity scalar V of each call (double, or a Jet for Jacobians):
//   viscous_force(v), dry_force(v [, sign function]), force(v [, sign function]),
//   sliding_force(v, direction)  the force while sliding in a direction, smooth in v;
//   static_level()               the largest force the contact holds at rest.
// At v = 0 the dry part is set-valued: the truth simulator handles sticking with static_level()
// and integrates sliding phases with sliding_force(), so its right-hand side stays smooth.

#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/sign.h"

namespace stobench {

template <typename P>
struct BasicCoulombViscousFriction {
  P coulomb = P(0);          ///< Fc >= 0, the Coulomb (dry) level
  P viscous = P(0);          ///< b >= 0, the viscous coefficient
  P static_friction = P(0);  ///< Fs: the level held at rest when above Fc (0 or <= Fc: no stiction)

  template <typename V>
  V viscous_force(const V& v) const {
    return viscous * v;  // P times V: a constant parameter adds no zero tangent
  }

  template <typename V>
  V dry_force(const V& v, const SignFunction& sgn = {}) const {
    return coulomb * sgn(v);
  }

  template <typename V>
  V force(const V& v, const SignFunction& sgn = {}) const {
    return dry_force(v, sgn) + viscous_force(v);
  }

  template <typename V>
  V sliding_force(const V& v, int direction) const {
    return V(coulomb) * V(direction) + viscous_force(v);
  }

  P static_level() const { return static_friction > coulomb ? static_friction : coulomb; }

  /// Every force level multiplied by factor (a mismatched nominal model).
  BasicCoulombViscousFriction scaled(double factor) const {
    return {coulomb * P(factor), viscous * P(factor), static_friction * P(factor)};
  }

  // Fitting (identification/friction_identification.h): the fitted parameters as an array, every entry
  // >= its lower bound.
  static constexpr int kParameterCount = 2;
  static constexpr const char* kParameterNames[kParameterCount] = {"coulomb", "viscous"};
  static constexpr double kParameterLowerBounds[kParameterCount] = {0.0, 0.0};

  /// This law with its fitted parameters replaced by p (of any scalar, e.g. ceres::Jet).
  template <typename T>
  BasicCoulombViscousFriction<T> with_parameters(const T* p) const {
    return {.coulomb = p[0], .viscous = p[1]};
  }
  void to_parameters(P* p) const {
    p[0] = coulomb;
    p[1] = viscous;
  }

  // For P = double only (member functions of a template are instantiated only when used):
  void validate() const {
    require_non_negative(coulomb, "friction.coulomb");
    require_non_negative(viscous, "friction.viscous");
    require_non_negative(static_friction, "friction.static_friction");
  }

  /// A bound on |P(v)| for |v| <= v_max.
  double bound(double v_max) const { return static_level() + viscous * v_max; }

  nlohmann::json describe() const {
    nlohmann::json j = {{"law", "coulomb_viscous"}, {"coulomb", coulomb}, {"viscous", viscous}};
    if (static_friction > coulomb) j["static_friction"] = static_friction;
    return j;
  }
};

using CoulombViscousFriction = BasicCoulombViscousFriction<double>;

}  // namespace stobench
