#pragma once
// LuGre dynamic friction on one joint (Canudas de Wit, Olsson, Åström and Lischinsky, "A new
// model for control of systems with friction", IEEE TAC 40(3), 1995, Section 2):
//   ż = v − σ0 |v| z / g(v),      F = σ0 z + σ1 ż + σ2 v,
// with the bristle deflection z, the Stribeck map g(v) = Fc + (Fs − Fc) exp(−(v/vs)²) (the
// paper's σ0 g(v); stribeck_friction.h's dry_level, reused) and the paper's parameters
// σ0 = 1e5 N/m, σ1 = √1e5 N s/m, σ2 = 0.4 N s/m, Fc = 1 N, Fs = 1.5 N, vs = 0.001 m/s.
//
// At constant v the bristle settles at z_ss = g(v) sign(v) / σ0, so F_ss = g(v) sign(v) + σ2 v:
// the Stribeck law. The static-law functions of the friction-law pattern (viscous_force,
// dry_force, force, sliding_force, static_level) return that steady state; they are what a
// nominal model, which cannot know z, uses. The truth simulator integrates z itself
// (kStates = 1, state_rate, force(v, z)): the law is smooth, so no stick-slip events, but stiff
// (the bristle's rate is σ0 |v| / g(v), up to 1e8 /s at 1 m/s), which stiffness_rate() reports.

#include <cmath>
#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/sign.h"
#include "stobench/plants/stribeck_friction.h"

namespace stobench {

template <typename P>
struct BasicLuGreFriction {
  static constexpr int kStates = 1;  ///< the bristle deflection z

  P bristle_stiffness = P(1e5);           ///< σ0 > 0 [N/m]
  P bristle_damping = P(std::sqrt(1e5));  ///< σ1 >= 0 [N s/m]
  /// g(v) and σ2: Fc = 1, Fs = 1.5, vs = 0.001, σ2 = 0.4, shape 2 (the 1995 paper's values).
  BasicStribeckFriction<P> steady_state{};

  /// ż = v − σ0 |v| z / g(v), the bristle dynamics.
  template <typename V>
  V state_rate(const V& v, const V& z) const {
    using std::abs;
    return v - V(bristle_stiffness) * abs(v) * z / steady_state.dry_level(v);
  }

  /// F = σ0 z + σ1 ż + σ2 v, the friction force.
  template <typename V>
  V force(const V& v, const V& z) const {
    return V(bristle_stiffness) * z + V(bristle_damping) * state_rate(v, z) + steady_state.viscous_force(v);
  }

  /// The bristle deflection at rest in sliding at constant velocity v: g(v) sign(v) / σ0.
  template <typename V>
  V steady_state_deflection(const V& v) const {
    return steady_state.dry_level(v) * sign(v) / V(bristle_stiffness);
  }

  /// The magnitude of ∂ż/∂z = σ0 |v| / g(v), the stiff eigenvalue an explicit integrator must resolve.
  double stiffness_rate(double v) const { return bristle_stiffness * std::abs(v) / steady_state.dry_level(v); }

  // The static law (the steady state), for nominal models and bounds:
  template <typename V>
  V viscous_force(const V& v) const {
    return steady_state.viscous_force(v);
  }
  template <typename V>
  V dry_force(const V& v, const SignFunction& sgn = {}) const {
    return steady_state.dry_force(v, sgn);
  }
  template <typename V>
  V force(const V& v, const SignFunction& sgn = {}) const {
    return steady_state.force(v, sgn);
  }
  template <typename V>
  V sliding_force(const V& v, int direction) const {
    return steady_state.sliding_force(v, direction);
  }
  P static_level() const { return steady_state.static_level(); }

  /// Force levels and damping coefficients multiplied by factor (model mismatch); σ0, which
  /// sets the pre-sliding stiffness rather than a force level, is kept.
  BasicLuGreFriction scaled(double factor) const {
    return {bristle_stiffness, bristle_damping * P(factor), steady_state.scaled(factor)};
  }

  // For P = double only:
  void validate() const {
    require_positive(bristle_stiffness, "friction.bristle_stiffness");
    require_non_negative(bristle_damping, "friction.bristle_damping");
    steady_state.validate();
    require_positive(steady_state.coulomb, "friction.coulomb (LuGre divides by g(v) >= Fc)");
  }

  /// A bound on |F| for |v| <= v_max once the bristle is in its invariant set |z| <= Fs / σ0
  /// (Canudas de Wit et al. 1995, Property 1): σ0 |z| + σ1 |ż| + σ2 |v|, with |ż| <= 2 |v|.
  double bound(double v_max) const {
    return steady_state.static_level() + (2.0 * bristle_damping + steady_state.viscous) * v_max;
  }

  nlohmann::json describe() const {
    nlohmann::json j = steady_state.describe();
    j["law"] = "lugre";
    j["bristle_stiffness"] = bristle_stiffness;
    j["bristle_damping"] = bristle_damping;
    return j;
  }
};

using LuGreFriction = BasicLuGreFriction<double>;

}  // namespace stobench
