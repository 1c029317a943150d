#pragma once
// Stribeck friction on one joint (the static map of LuGre, Canudas de Wit et al. 1995):
//   P(v) = g(v) sign(v) + σ2 v,   g(v) = Fc + (Fs − Fc) exp(−|v / vs|^δ),
// with the static level Fs >= Fc above the Coulomb level, the Stribeck velocity vs > 0 and the
// shape exponent δ (2 in Canudas de Wit et al.; 1 in some rigs). Follows the friction-law
// pattern of coulomb_viscous_friction.h.

#include <cmath>
#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/sign.h"

namespace stobench {

template <typename P>
struct BasicStribeckFriction {
  P coulomb = P(1);                ///< Fc, the Coulomb level
  P static_friction = P(1.5);      ///< Fs >= Fc, the level at rest
  P stribeck_velocity = P(0.001);  ///< vs > 0
  P viscous = P(0.4);              ///< σ2 >= 0
  double shape = 2.0;              ///< δ, the Stribeck exponent (not fitted)

  /// g(v) = Fc + (Fs − Fc) exp(−|v/vs|^δ): the dry level at velocity v.
  template <typename V>
  V dry_level(const V& v) const {
    using std::abs;
    using std::exp;
    using std::pow;
    const V ratio = abs(v / V(stribeck_velocity));
    const V decay = shape == 2.0 ? exp(-ratio * ratio) : exp(-pow(ratio, V(shape)));
    return V(coulomb) + (V(static_friction) - V(coulomb)) * decay;
  }

  template <typename V>
  V viscous_force(const V& v) const {
    return V(viscous) * v;
  }

  template <typename V>
  V dry_force(const V& v, const SignFunction& sgn = {}) const {
    return dry_level(v) * sgn(v);
  }

  template <typename V>
  V force(const V& v, const SignFunction& sgn = {}) const {
    return dry_force(v, sgn) + viscous_force(v);
  }

  template <typename V>
  V sliding_force(const V& v, int direction) const {
    return dry_level(v) * V(direction) + viscous_force(v);
  }

  P static_level() const { return static_friction; }

  // Fitting (identification/friction_identification.h): the fitted parameters as an array, every entry
  // >= its lower bound (δ is not fitted). The second entry is Fs − Fc, so that box bounds alone keep Fs >= Fc; vs stays
  // away from 0, where v / vs is undefined.
  static constexpr int kParameterCount = 4;
  static constexpr const char* kParameterNames[kParameterCount] = {"coulomb", "static_minus_coulomb",
                                                                   "stribeck_velocity", "viscous"};
  static constexpr double kParameterLowerBounds[kParameterCount] = {0.0, 0.0, 1e-9, 0.0};

  /// This law with its fitted parameters replaced by p (of any scalar); the shape δ is kept.
  template <typename T>
  BasicStribeckFriction<T> with_parameters(const T* p) const {
    return {
        .coulomb = p[0], .static_friction = p[0] + p[1], .stribeck_velocity = p[2], .viscous = p[3], .shape = shape};
  }
  void to_parameters(P* p) const {
    p[0] = coulomb;
    p[1] = static_friction - coulomb;
    p[2] = stribeck_velocity;
    p[3] = viscous;
  }

  /// Every force level multiplied by factor (a mismatched nominal model).
  BasicStribeckFriction scaled(double factor) const {
    return {coulomb * P(factor), static_friction * P(factor), stribeck_velocity, viscous * P(factor), shape};
  }

  // For P = double only:
  void validate() const {
    require_non_negative(coulomb, "friction.coulomb");
    require_non_negative(viscous, "friction.viscous");
    require_positive(stribeck_velocity, "friction.stribeck_velocity");
    require_positive(shape, "friction.shape");
    require(std::isfinite(static_friction) && static_friction >= coulomb,
            "friction.static_friction must be finite and >= friction.coulomb (" + describe_value(coulomb) + "), got " +
                describe_value(static_friction));
  }

  /// A bound on |P(v)| for |v| <= v_max (g(v) <= max(Fs, Fc)).
  double bound(double v_max) const { return std::max(static_friction, coulomb) + viscous * v_max; }

  nlohmann::json describe() const {
    return {{"law", "stribeck"},
            {"coulomb", coulomb},
            {"static_friction", static_friction},
            {"stribeck_velocity", stribeck_velocity},
            {"viscous", viscous},
            {"shape", shape}};
  }
};

using StribeckFriction = BasicStribeckFriction<double>;

}  // namespace stobench
