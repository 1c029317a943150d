#pragma once
// The super-twisting observer's discretizations (estimators/super_twisting_step.h) compared on the
// paper's example across δ: accuracy after convergence (Theorem 2's max |e1|, max |e2|), chattering
// (total variation of x̂2 over the accuracy window relative to the truth's: 1 is a chatter-free
// estimate, explicit Euler's sign switching adds ~ α δ per switch), the friction estimate from the
// equivalent injection, and the cost of one step. The controller is fed the true state, so every
// scheme sees the same samples at a given δ.

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "bench/experiments/paper_example.h"
#include "bench/experiments/theorem2_sweep.h"

namespace stobench {

/// The total variation Σ |x_{k+1} − x_k| over the samples with t_k >= t_from.
double total_variation_from(const std::vector<double>& t, const std::vector<double>& x, double t_from);

/// The equivalent injection against the acceleration the paper's observer model omits,
/// ξ = −(Ps/J) sign θ̇, over the accuracy window, at the samples where the pendulum moves and its
/// velocity has kept its sign for at least settle_time (the filter's lag after a jump of ξ).
struct FrictionEstimateError {
  double max_abs_error = 0.0;  ///< max |equivalent injection − ξ| [rad/s²]; NaN when no sample qualifies
  long samples = 0;            ///< how many samples qualified
};
FrictionEstimateError friction_estimate_error(const PaperExampleConfig& config, const PaperExampleRun& run,
                                              double settle_time);

struct DiscretizationPoint {
  Discretization discretization = Discretization::kExplicitEuler;
  double delta = 0.0;
  double max_position_error = 0.0;    ///< max |e1| over the accuracy window [rad]
  double max_velocity_error = 0.0;    ///< max |e2| over the accuracy window [rad/s]
  double estimate_variation = 0.0;    ///< total variation of x̂2 over the window
  double truth_variation = 0.0;       ///< total variation of θ̇ over the window
  double chattering_ratio = 0.0;      ///< estimate_variation / truth_variation
  FrictionEstimateError friction;     ///< with settle_time = 5 τ
  std::optional<double> ns_per_step;  ///< wall-clock cost of one step; none when not timed
};

struct DiscretizationFit {
  Discretization discretization = Discretization::kExplicitEuler;
  std::optional<LogLogFit> position;  ///< none when some max |e1| is exactly 0 (no log)
  LogLogFit velocity;
  double gamma1 = 0.0;  ///< max over δ of max|e1| / δ²
  double gamma2 = 0.0;  ///< max over δ of max|e2| / δ
};

struct DiscretizationStudy {
  std::vector<DiscretizationPoint> points;  ///< scheme-major, δ in the order given
  std::vector<DiscretizationFit> fits;      ///< one per scheme
};

/// The paper's example (base, its discretization ignored) for every scheme and δ (at least two
/// δ, all > 0). Each step is timed over repeated runs of at least timing_seconds of wall clock
/// when timing_seconds > 0.
DiscretizationStudy run_discretization_study(const PaperExampleConfig& base, const std::vector<Discretization>& schemes,
                                             const std::vector<double>& deltas, double timing_seconds);

nlohmann::json to_json(const DiscretizationStudy& study);

}  // namespace stobench
