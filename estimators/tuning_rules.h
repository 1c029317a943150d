#pragma once
// The tuning rules: every estimator's parameters from what a scenario knows, so that a
// comparison is fair without hand tuning. One bandwidth rule serves every linear design.
//
// Knowledge: the sampling interval δ, the measurement noise level σ (standard deviation, 0 if
// noise-free), a bound B on the acceleration the estimator does not know (f+ for a model-based
// observer, the whole |q̈| bound for a model-free one), and the initial uncertainty.
//
// The bandwidth rule (linear observers and Kalman filters):
//   ω_s = 2π / (20 δ)                 sample at least 20 times per period of the observer's
//                                      bandwidth (the rule of thumb for sampled designs of Franklin,
//                                      Powell and Workman, "Digital Control of Dynamic Systems",
//                                      §11.2), so the discrete observer behaves like its design;
//   σ_eff = max(σ, B / ω_s²)          the noise level at which the noise-limited bandwidth meets
//                                      the sampling limit (a floor for noise-free data);
//   ω = sqrt(B / σ_eff)               an unknown acceleration B leaves a position error of
//                                      order B/ω² in a second-order linear observer; ω balances it
//                                      against the noise σ it lets through.
// Then:
//   luenberger: ωn = ω, ζ = 1/√2 (Butterworth, the least damping without resonance).
//   high_gain:  a1 = 2, a2 = 1 (Khalil's double pole), ε = 1/ω.
//   kalman:     r = σ_eff², white acceleration q_w = r δ ω⁴ (= B² δ): the continuous limit of the
//               constant-velocity filter has the Butterworth poles of bandwidth (q_w / (r δ))^{1/4}
//               (Bar-Shalom, Li and Kirubarajan §6.3), i.e. exactly ω.
//   kalman_ca:  r = σ_eff², white jerk q_w = r δ ω⁶ (third-order Butterworth of bandwidth ω).
//   ekf:        r = σ_eff², q_v = r δ ω⁴ with B = f+ (the unknown part of the model), P0 from
//               the initial uncertainty.
//   ekf_friction: as ekf, plus the friction level c: P0 = f+², random walk q_c = q_v, sign
//               width w = f+ / ω (the velocity error the filter expects; below it the sign of q̇
//               is not known anyway).
//   levant:     L = B (the bound on |q̈|), λ = 1.5 sqrt(L), α = 1.1 L (Levant 1998).
//   super_twisting: condition (5) with α = 3 f+ (gain_design.h, design_gains_condition5), q = 0.1.

#include "stobench/estimators/gain_design.h"

namespace stobench {

struct ScenarioKnowledge {
  double delta = 1e-5;                   ///< sampling interval δ [s]
  double noise_std = 0.0;                ///< σ of the position measurement noise
  double f_plus = 0.0;                   ///< bound on what the nominal model leaves out [position/s²]; 0: unknown
  double acceleration_bound = 0.0;       ///< bound on |q̈| [position/s²], for model-free estimators; 0: unknown
  double initial_position_spread = 1.0;  ///< standard deviation of the initial position error
  double initial_velocity_spread = 1.0;  ///< standard deviation of the initial velocity error
  double condition5_q = 0.1;             ///< q of condition (5), for the super-twisting rule
};

/// ω_s = 2π / (20 δ).
double sampling_bandwidth(double delta);
/// σ_eff = max(σ, B / ω_s²).
double effective_noise_std(const ScenarioKnowledge& k, double unknown_acceleration_bound);
/// ω = sqrt(B / σ_eff).
double observer_bandwidth(const ScenarioKnowledge& k, double unknown_acceleration_bound);

// Each rule checks the knowledge it reads, and only that (a model-free rule needs no f+; which rule
// reads which is bench/registry/rule_knowledge.h), and gives one value per parameter, the same for
// every coordinate (bench/registry/tuned_params.h writes them in the form a scenario's "params" takes).

struct LuenbergerDesign {
  double omega_n = 0.0;  ///< ωn [1/s]
  double zeta = 0.0;     ///< ζ
};
struct HighGainDesign {
  double a1 = 0.0;
  double a2 = 0.0;
  double epsilon = 0.0;  ///< ε [s]
};
struct KalmanDesign {
  double noise_density = 0.0;         ///< q_w, white acceleration (kalman) or jerk (kalman_ca)
  double measurement_variance = 0.0;  ///< r [position²]
};
struct EkfDesign {
  double measurement_variance = 0.0;       ///< r
  double acceleration_density = 0.0;       ///< q_v
  double initial_position_variance = 0.0;  ///< P0 of q
  double initial_velocity_variance = 0.0;  ///< P0 of q̇
  double friction_walk_density = 0.0;      ///< q_c (ekf_friction)
  double initial_friction_variance = 0.0;  ///< P0 of c (ekf_friction)
  double friction_sign_width = 0.0;        ///< w (ekf_friction)
};

SuperTwistingGains super_twisting_rule(const ScenarioKnowledge& k);
LuenbergerDesign luenberger_rule(const ScenarioKnowledge& k);
HighGainDesign high_gain_rule(const ScenarioKnowledge& k);
/// kinematic_order 2: constant velocity (kalman); 3: constant acceleration (kalman_ca).
KalmanDesign kalman_rule(const ScenarioKnowledge& k, int kinematic_order);
/// augment_friction: also the friction level's random walk, P0 and sign width (ekf_friction).
EkfDesign ekf_rule(const ScenarioKnowledge& k, bool augment_friction);
/// Levant's L, the bound on |q̈|.
double levant_rule(const ScenarioKnowledge& k);

}  // namespace stobench
