#pragma once
// Friction identification with Ceres: from a logged run to the parameters of the model
//   J q̈ + P(q̇) + G sin q + c = u        (plants/friction_joint.h)
// per joint, with standard errors, correlations, the bound f+ of the paper's condition (5) and
// super-twisting gains. P is one of the simulator's own friction laws, evaluated on ceres::Jet:
// coulomb_viscous (Fc, b) or stribeck (Fc, Fs − Fc, vs, σ2), which is also LuGre's static map.
// The joints of an n-joint log are fitted one by one (decoupled joints: M diagonal, C = 0).
//
// Two fits, run in order (docs/identification.md):
//  1. Equation error (fast, and the starting point of 2): the model's residual
//       r_k = J a_k + P_w(v_k) + G sin y_k + c − (u_{k−1} + u_k)/2
//     with v_k, a_k from a quadratic Savitzky–Golay smoother over 2m+1 samples (Savitzky and
//     Golay 1964; the average input is the held input on either side of t_k), and the sign in P
//     smoothed as tanh(v / w), w annealed from 3 % of max |v| down by factors of sqrt(10).
//  2. Simulation error, multiple shooting (Bock and Plitt 1984): the log is cut into segments,
//     each with its own initial state (q, q̇) as unknowns; the model is integrated over each
//     segment with RK4 under the held input inside the cost (autodiff through the integrator),
//     the residuals are y_k − q(t_k), and the end of each segment must meet the next segment's
//     initial state (continuity residuals). The dry force is discontinuous at q̇ = 0 and sticking
//     is not differentiable, so only sliding segments (|v| above a margin, one direction) are
//     used, with the exact dry force of that direction: on them the model is the simulator's.
// Bounds keep every friction parameter >= 0 and Fs >= Fc. A robust loss (Huber or Cauchy) guards
// against outliers; the covariance (ceres::Covariance at the solution, with Huber's sandwich
// factor E[ψ²]/E[ψ']² for a robust loss, Huber 1981 §7.6) gives standard errors and
// correlations. Those assume the law is the joint's, so its residuals are white noise; a second,
// robust covariance does not: the sandwich A⁻¹ B A⁻¹ (Huber 1967, White 1982) with the scores
// summed over each shooting segment before B is formed (clustered, Liang and Zeger 1986), since a
// law that misses the joint's friction leaves residuals correlated along a segment.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "identification/fit_progress.h"
#include "identification/log_csv.h"
#include "stobench/estimators/gain_design.h"

namespace stobench {

enum class FrictionModel { kCoulombViscous, kStribeck };
enum class RobustLoss { kNone, kHuber, kCauchy };

struct IdentificationOptions {
  FrictionModel model = FrictionModel::kCoulombViscous;
  double stribeck_shape = 2.0;  ///< δ of the Stribeck law, not fitted
  bool fit_inertia = true;      ///< otherwise J is known and equals `inertia`
  double inertia = 1.0;         ///< the known J, or the starting value when fitted
  bool fit_gravity = false;     ///< fit G of G sin q (otherwise G = 0)
  bool fit_offset = false;      ///< fit c (otherwise c = 0)

  int smoother_half_width = 10;  ///< m: the smoother's window has 2m + 1 samples
  /// m of the smoother of the reference acceleration that f+'s observed term compares the model
  /// with (wider than the fit's: its noise falls as m^{-5/2})
  int reference_half_width = 50;
  int annealing_steps = 4;       ///< tanh widths max|v| × 10^{-1.5}, ..., in steps of 10^{-1/2}
  bool simulation_error = true;  ///< run fit 2 (otherwise the equation error is the result)
  int segment_length = 100;      ///< samples per shooting segment
  /// Each sliding segment's end must meet the next one's initial state (one trajectory across
  /// them); false: every segment starts from its own state, so that a drift of the free
  /// simulation builds up over one segment at most (a closed-loop log, docs/identification.md).
  bool link_segments = true;
  int substeps = 1;              ///< RK4 steps per sample interval inside the cost
  double sliding_margin = 0.02;  ///< a segment is sliding if |v| > this × max |v| throughout
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 0.0;  ///< 0: 1.345 (Huber) or 2.385 (Cauchy) robust standard deviations
  int max_iterations = 100;
  int threads = 1;

  double k_sigma = 3.0;         ///< f+ is evaluated k standard errors towards the larger bound
  double velocity_range = 0.0;  ///< |q̇| <= this for f+; 0: the largest |v| in the log
  bool nominal_viscous = true;  ///< the observer's model holds J, G, c and σ2 q̇ (else no friction)
  double q = 0.5;               ///< the q of condition (5)
  double lambda_safety = 1.1;   ///< λ = this × the λ bound of (5)

  /// Told where the fit is as it runs: each stage's start and each solver iteration (none: silent).
  /// Not part of describe(): it changes no result.
  FitProgressReport progress;

  void validate() const;
  nlohmann::json describe() const;
};

/// One unknown (or a value derived from them), in SI units.
struct ParameterEstimate {
  std::string name;
  double value = 0.0;
  double standard_error = 0.0;
  bool fitted = true;  ///< false: held at its given value (standard error 0)
  /// The sandwich's standard error, which holds when the law is not the joint's (friction
  /// identification only; see JointIdentification::robust_clusters).
  std::optional<double> robust_standard_error;
};

/// The estimate named `name` of a fit's list (throws std::invalid_argument naming the fit, `what`).
const ParameterEstimate& find_parameter(const std::vector<ParameterEstimate>& parameters, const std::string& name,
                                        const std::string& what);

/// One Ceres solve, with its summary kept.
struct FitStage {
  std::string name;
  std::string report;  ///< ceres::Solver::Summary::BriefReport()
  std::string termination;
  int iterations = 0;
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double seconds = 0.0;
  bool usable = false;  ///< Ceres's IsSolutionUsable()
  /// Ceres stopped on a tolerance; false when it stopped at its iteration (or time) cap with a
  /// usable but unfinished solution (NO_CONVERGENCE).
  bool converged = false;
};

struct ResidualStatistics {
  long count = 0;
  double rms = 0.0;
  double max_abs = 0.0;
  double robust_sigma = 0.0;  ///< 1.4826 × the median absolute residual
  long beyond_3_sigma = 0;    ///< residuals beyond 3 robust sigmas (outliers)
};

/// Whether the position residuals of the simulation-error fit are white, as they are when the
/// law is the joint's and the sensor noise is white (the portmanteau test of Ljung and Box 1978,
/// over pairs of samples k apart: z_k = ρ_k n / sqrt(n_k) for n residuals and n_k pairs,
/// Q = Σ_{k=1..lags} z_k², χ² with `lags` degrees of freedom when the residuals are white).
struct ResidualWhiteness {
  bool tested = false;  ///< false for the equation error alone (its smoother correlates them)
  int lags = 0;
  double lag1_autocorrelation = 0.0;  ///< ρ_1
  double statistic = 0.0;             ///< Q
  double p_value = 1.0;               ///< P(χ²_lags > Q)
};

/// The fit of one law to the log, for the comparison of the laws a user could choose: the
/// Bayesian information criterion BIC = n ln(RSS / n) + k ln n of the residuals the estimate is
/// fitted to (positions of the sliding segments, or the equation error), k the law's free
/// parameters (the segments' states are the same for every law).
struct LawFit {
  std::string model;
  long samples = 0;
  double residual_sum_of_squares = 0.0;
  int parameters = 0;
  double bic = 0.0;
  std::string error;  ///< why the law could not be fitted (then the rest is unset)
};

/// Where one start of the shooting fit ended: the restarts of a Stribeck fit whose dip the
/// equation error did not place (the equation error's estimate, then the initial guess).
struct FitStart {
  std::string start;
  double residual_sum_of_squares = 0.0;  ///< of the position residuals [rad²]
  std::vector<double> parameters;        ///< θ at its end: the friction parameters, J, G, c
  bool kept = false;                     ///< the lower: the reported estimate
};

/// f+ of condition (5), term by term (each an acceleration bound).
struct FPlusBound {
  double velocity_range = 0.0;    ///< |q̇| <= this
  double unknown_friction = 0.0;  ///< max |ξ| = max |P_unknown(q̇)| / J, at the k-σ parameters
  /// What the log shows, whatever the law: the largest |a_k − f̂(y_k, v_k, u_k)| along the log, the
  /// observer's model error against the reference acceleration a_k (a non-causal smoother).
  double observed_unknown = 0.0;
  double reference_noise = 0.0;  ///< the standard deviation of a_k's sensor noise, from the log
  /// max(0, observed_unknown + 3 reference_noise − the fitted law's max |ξ| at the estimate): the
  /// model error the fitted law does not cover.
  double residual_margin = 0.0;
  double velocity_mismatch = 0.0;    ///< |f(x2) − f(x̂2)| <= σ2 |e2| / J with |e2| <= range
  double nominal_uncertainty = 0.0;  ///< k σ of G, c and J in the observer's model
  double total = 0.0;
  double at_estimate = 0.0;  ///< the same bound at the estimate itself (no margin)
  /// max |q̈| along the log by the identified model: the Lipschitz bound L a model-free
  /// differentiator (Levant 1998) needs, since for it all of q̈ is unknown.
  double acceleration_bound = 0.0;
};

struct GainRecommendation {
  std::string rule;
  SuperTwistingGains gains;
  GainCheck check;  ///< condition (5) for these gains and f+, with its margin
};

struct JointIdentification {
  int joint = 0;
  std::vector<ParameterEstimate> parameters;   ///< fitted coordinates, then derived values
  std::vector<std::string> correlation_names;  ///< the fitted parameters, in matrix order
  Eigen::MatrixXd correlation;
  ResidualStatistics equation_residuals;  ///< [N m] at the equation-error estimate
  ResidualStatistics position_residuals;  ///< [rad] of the simulation-error fit
  std::vector<FitStage> stages;
  std::size_t estimate_stage = 0;  ///< the stage whose solution is the reported estimate
  long sliding_segments = 0;
  long segments = 0;
  /// The clusters of the sandwich covariance: the sliding segments (simulation error), or blocks
  /// of segment_length samples (equation error alone).
  long robust_clusters = 0;
  std::vector<FitStart> starts;  ///< empty when the shooting fit did not restart
  ResidualWhiteness whiteness;
  std::vector<LawFit> laws;  ///< the chosen law first, then the others (compare_laws)
  FPlusBound f_plus;
  std::vector<GainRecommendation> gains;   ///< condition (5), then Levant's rule
  nlohmann::json model;                    ///< the fitted FrictionJoint's describe()
  std::vector<double> simulated_position;  ///< per sample; NaN outside sliding segments
  std::vector<double> smoothed_velocity;   ///< the smoother's (or the log's) velocity

  /// Whether the solve the reported estimate comes from converged (earlier passes and discarded
  /// restarts may not have; they are warnings, this is a failure).
  bool estimate_converged() const { return stages.at(estimate_stage).converged; }

  /// The estimate of a parameter by name (throws std::invalid_argument if there is none).
  const ParameterEstimate& parameter(const std::string& name) const;
};

struct Identification {
  IdentificationOptions options;
  std::vector<JointIdentification> joints;
  /// What makes the estimate doubtful: residuals that are not white, starts that ended in
  /// different minima, a law clearly worse than another (compare_laws), each naming the joint and
  /// the numbers.
  std::vector<std::string> warnings;
  double seconds = 0.0;
};

/// The residuals are called not white when the portmanteau test's p-value is below this.
inline constexpr double kWhitenessPValue = 1e-3;
/// Two starts ended in different minima when their residual sums of squares differ by more than
/// this fraction (passes that end in one minimum agree far closer: each stops at a relative cost
/// change of 1e-12, and the reweighting passes move the weights by less than this).
inline constexpr double kDistinctMinima = 1e-2;
/// A law is clearly worse than another when its BIC is larger by more than this ("very strong"
/// evidence for the other, Kass and Raftery 1995).
inline constexpr double kClearlyWorseBic = 10.0;

Identification identify(const MotionLog& log, const IdentificationOptions& options);

/// Adds to `warnings` "local minima" for each joint whose shooting fit's starts ended apart (their
/// residual sums of squares differ by more than kDistinctMinima), naming where each ended; restarts
/// that agree say nothing. identify calls it.
void warn_of_distinct_minima(Identification& identification);

/// Fits every other law to the same log with the same options, lists each joint's fits in
/// `laws` (the chosen law's first) and adds a warning where the chosen law's BIC exceeds another's
/// by more than kClearlyWorseBic.
void compare_laws(const MotionLog& log, Identification& identification);

nlohmann::json to_json(const Identification& identification);

/// t, y, simulated q, residual and smoothed velocity of joint j at every stride-th sample (from
/// the first), for the fit plot.
std::string fit_csv(const MotionLog& log, const JointIdentification& joint, long stride = 1);

/// The stride of the fit trace: the smallest that keeps it within max_rows rows.
long fit_csv_stride(long samples, long max_rows);

const char* to_string(FrictionModel model);
const char* to_string(RobustLoss loss);

}  // namespace stobench
