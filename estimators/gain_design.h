#pragma once
// Gain rules for the super-twisting observer and Levant's differentiator.
//
// Condition (5) of Davila, Fridman and Levant (2004), for 0 < q < 1:
//   α > f+,   λ > sqrt(2 / (α − f+)) (α + f+) (1 + q) / (1 − q).
// It is sufficient, not necessary: the proof's majorant curve contracts by (1 − q)/(1 + q) per
// turn around the origin.

namespace stobench {

struct GainCheck {
  bool satisfied = false;  ///< both inequalities of (5) hold
  bool alpha_exceeds_f_plus = false;
  double lambda_min = 0.0;  ///< the bound on λ of (5); +infinity when α <= f+
  double margin = 0.0;      ///< λ / lambda_min − 1: > 0 when (5) holds; −1 when α <= f+
};

/// Checks (5) for one coordinate. Throws std::invalid_argument when α <= 0, λ <= 0, f+ < 0,
/// or q is not in (0, 1).
GainCheck check_condition5(double alpha, double lambda, double f_plus, double q);

/// The λ bound of (5) for given α > f+ (throws otherwise).
double condition5_lambda_min(double alpha, double f_plus, double q);

/// The λ bound of (5) as q → 0, sqrt(2 / (α − f+)) (α + f+): a λ at or below it satisfies (5)
/// for no q in (0, 1).
double condition5_lambda_infimum(double alpha, double f_plus);

struct SuperTwistingGains {
  double alpha = 0.0;
  double lambda = 0.0;
};

/// Gains that satisfy (5) for a bound f+ > 0.
/// α = 3 f+ minimises the λ bound of (5) over α: with s = α − f+, the bound is proportional to
/// sqrt(s) + 2 f+ / sqrt(s), smallest at s = 2 f+, where it equals 4 sqrt(f+) (1 + q) / (1 − q).
/// λ is then lambda_safety (> 1) times that bound.
SuperTwistingGains design_gains_condition5(double f_plus, double q, double lambda_safety = 1.1);

/// Levant's robust exact differentiator rule (Levant 1998, the paper's Remark 2), for a
/// Lipschitz bound L > 0 of the differentiated signal's derivative: λ = 1.5 sqrt(L), α = 1.1 L.
SuperTwistingGains levant_gains(double lipschitz_bound);

}  // namespace stobench
