#pragma once
// One step of the super-twisting injection, for one coordinate, in each discretization.
//
// Both the super-twisting observer (Davila, Fridman and Levant 2004, eq. (3)-(4)) and Levant's
// first-order robust exact differentiator (Levant 1998) integrate, coordinate by coordinate,
//   z1' = z2 + λ |e|^{1/2} sign(e),   z2' = φ + α sign(e),   e = y − z1,
// with φ = f(t, y, ẑ2, u) for the observer (the model term) and φ = 0 for the differentiator
// (its gains are λ = λ1 L^{1/2}, α = λ0 L). These functions are the step of that system over δ,
// so that both estimators share it; they allocate nothing and inline.
//
// Discretizations (accuracy orders after convergence, noise-free y: |e1| <= γ1 δ², |e2| <= γ2 δ
// for every one, by the homogeneity argument of Levant (2003) behind the paper's Theorem 2):
//  - explicit Euler, the paper's (9): e, sign(e) and φ at t_k. The sign switches every few samples
//    in sliding, so ẑ2 chatters with amplitude ~ α δ.
//  - semi-implicit: φ explicit (t_k, y_k, ẑ2(t_k)); the injection implicit, i.e. backward Euler on
//    the set-valued sign (Brogliato, Polyakov and Efimov, "The implicit discretization of the
//    super-twisting sliding-mode control algorithm", IEEE TAC 65(8), 2020), with e at t_{k+1},
//    which uses the new sample y_{k+1}. In sliding it gives ẑ1 = y exactly and ẑ2 the backward
//    difference (y_{k+1} − y_k)/δ: no chattering, |e1| = 0 at the samples, |e2| = O(δ). Sliding
//    holds while |y_{k+1} − 2 y_k + y_{k−1} − δ² φ| <= α δ², i.e. while the unmodelled acceleration,
//    plus half a jump of the held input, stays below α; a step leaving it costs e1 = O(δ²).
//  - implicit: as semi-implicit, with the model term at the new point too,
//    φ = f(t_{k+1}, y_{k+1}, ẑ2(t_{k+1}), u_k): full backward Euler. The set-valued part has the
//    closed form below; the model term is solved by fixed-point iteration (in the observer).
// Not here: the eigenvalue-mapping discretization of Koch and Reichhartinger (Automatica 2019).

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

namespace stobench {

enum class Discretization { kExplicitEuler, kSemiImplicit, kImplicit };

inline constexpr std::array<Discretization, 3> kAllDiscretizations = {
    Discretization::kExplicitEuler, Discretization::kSemiImplicit, Discretization::kImplicit};

/// The stable name, used in params(), on the command line and in result files.
constexpr std::string_view discretization_name(Discretization d) {
  switch (d) {
    case Discretization::kExplicitEuler:
      return "explicit_euler";
    case Discretization::kSemiImplicit:
      return "semi_implicit";
    case Discretization::kImplicit:
      return "implicit";
  }
  return "unknown";
}

/// "explicit_euler, semi_implicit, implicit", for help texts and error messages.
inline std::string discretization_names() {
  std::string names;
  for (Discretization d : kAllDiscretizations)
    names += (names.empty() ? "" : ", ") + std::string(discretization_name(d));
  return names;
}

/// The discretization named name; throws std::invalid_argument naming the accepted names.
inline Discretization parse_discretization(std::string_view name) {
  for (Discretization d : kAllDiscretizations) {
    if (discretization_name(d) == name) return d;
  }
  throw std::invalid_argument("discretization must be one of " + discretization_names() + ", got '" +
                              std::string(name) + "'");
}

/// sign(0) = 0, the centre of Filippov's set-valued sign.
constexpr double sign_of(double v) { return static_cast<double>((v > 0.0) - (v < 0.0)); }

/// What one step adds (explicit) or where it lands (implicit), and the injection α s it applied:
/// s = sign(e) for the explicit step, s ∈ Sgn(e_{k+1}) ⊂ [−1, 1] for the implicit one.
struct SuperTwistingIncrement {
  double dz1 = 0.0;
  double dz2 = 0.0;
  double injection = 0.0;
};

struct SuperTwistingPoint {
  double z1 = 0.0;
  double z2 = 0.0;
  double injection = 0.0;
};

/// Explicit Euler, the paper's (9), from e = y_k − z1(t_k), z2 = z2(t_k) and φ at t_k:
///   z1(t_{k+1}) = z1 + δ (z2 + λ |e|^{1/2} sign e),   z2(t_{k+1}) = z2 + δ (φ + α sign e).
inline SuperTwistingIncrement explicit_super_twisting_increment(double e, double z2, double phi, double alpha,
                                                                double lambda, double delta) {
  const double s = sign_of(e);
  return {delta * (z2 + lambda * std::sqrt(std::abs(e)) * s), delta * (phi + alpha * s), alpha * s};
}

/// Backward Euler on the set-valued sign (Brogliato, Polyakov and Efimov 2020), from
/// z1 = z1(t_k), z2 = z2(t_k), the new sample y_next = y_{k+1} and the model term φ:
///   z1⁺ = z1 + δ (z2⁺ + λ |e⁺|^{1/2} s),  z2⁺ = z2 + δ (φ + α s),  s ∈ Sgn(e⁺),  e⁺ = y_next − z1⁺.
inline SuperTwistingPoint implicit_super_twisting_step(double z1, double z2, double y_next, double phi, double alpha,
                                                       double lambda, double delta) {
  // Substituting z2⁺ into z1⁺:  e⁺ + (δ λ |e⁺|^{1/2} + δ² α) s = b,  b = y_next − z1 − δ z2 − δ² φ.
  const double b = y_next - z1 - delta * z2 - delta * delta * phi;
  const double sliding_level = alpha * delta * delta;
  SuperTwistingPoint next;
  double s;
  if (std::abs(b) <= sliding_level) {
    // Sliding: e⁺ = 0 solves it with s = b / (α δ²) ∈ [−1, 1], the only solution.
    s = b / sliding_level;
    next.z1 = y_next;
  } else {
    // e⁺ ≠ 0, s = sign(b); r = |e⁺|^{1/2} > 0 solves r² + δλ r − (|b| − α δ²) = 0. The positive root,
    // written without the cancellation of −δλ + sqrt(·) when δλ dominates:
    s = sign_of(b);
    const double excess = std::abs(b) - sliding_level;
    const double r = 2.0 * excess / (delta * lambda + std::sqrt(delta * delta * lambda * lambda + 4.0 * excess));
    next.z1 = y_next - s * r * r;
  }
  next.z2 = z2 + delta * (phi + alpha * s);
  next.injection = alpha * s;
  return next;
}

}  // namespace stobench
