#include "bench/experiments/discretization_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

/// Wall-clock nanoseconds per observer step over the run's samples, repeated for at least
/// `seconds`. The steady clock measures cost only; no result depends on it.
double time_steps(const PaperExampleConfig& config, const std::vector<Sample<1>>& samples, double seconds) {
  PaperObserver observer = make_paper_observer(config);
  using Clock = std::chrono::steady_clock;
  long steps = 0;
  double checksum = 0.0;
  const Clock::time_point start = Clock::now();
  Clock::duration elapsed{};
  do {
    observer.reset({});
    for (const Sample<1>& s : samples) checksum += observer.step(s).qdot[0];
    steps += static_cast<long>(samples.size());
    elapsed = Clock::now() - start;
  } while (std::chrono::duration<double>(elapsed).count() < seconds);
  // Keeps the loop from being optimized away.
  volatile double sink = checksum;
  static_cast<void>(sink);
  return std::chrono::duration<double, std::nano>(elapsed).count() / static_cast<double>(steps);
}

nlohmann::json optional_json(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

double total_variation_from(const std::vector<double>& t, const std::vector<double>& x, double t_from) {
  require(t.size() == x.size(), "total variation needs as many times as values");
  double variation = 0.0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t[k - 1] >= t_from) variation += std::abs(x[k] - x[k - 1]);
  }
  return variation;
}

FrictionEstimateError friction_estimate_error(const PaperExampleConfig& config, const PaperExampleRun& run,
                                              double settle_time) {
  require_non_negative(settle_time, "friction estimate settle_time");
  const Pendulum plant = Pendulum::paper();
  FrictionEstimateError error;
  double moving_since = std::numeric_limits<double>::infinity();  // start of the current sign run of θ̇
  double previous_sign = 0.0;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    const double v = run.truth[k].qdot[0];
    const double s = sign_of(v);
    if (s != previous_sign) moving_since = run.t[k];
    previous_sign = s;
    if (s == 0.0 || run.t[k] < config.accuracy_window_start || run.t[k] - moving_since < settle_time) continue;
    // The observer's model holds every term but the Coulomb one: ξ = −(Ps/J) sign θ̇.
    const double xi = -plant.joint_friction.dry_force(v) / plant.inertia;
    error.max_abs_error = std::max(error.max_abs_error, std::abs(run.equivalent_injection[k] - xi));
    ++error.samples;
  }
  if (error.samples == 0) error.max_abs_error = std::numeric_limits<double>::quiet_NaN();
  return error;
}

DiscretizationStudy run_discretization_study(const PaperExampleConfig& base, const std::vector<Discretization>& schemes,
                                             const std::vector<double>& deltas, double timing_seconds) {
  require(!schemes.empty(), "the discretization study needs at least one discretization");
  require(deltas.size() >= 2, "the discretization study needs at least two sampling intervals");
  require_non_negative(timing_seconds, "discretization study timing_seconds");
  DiscretizationStudy study;
  for (Discretization scheme : schemes) {
    DiscretizationFit fit;
    fit.discretization = scheme;
    std::vector<double> e1, e2;
    for (double delta : deltas) {
      PaperExampleConfig config = base;
      config.delta = delta;
      config.discretization = scheme;
      config.feedback = ControllerFeedback::kTrueState;
      const PaperExampleRun run = run_paper_example(config);
      const PaperExampleSummary summary = summarize(config, run);
      DiscretizationPoint p;
      p.discretization = scheme;
      p.delta = delta;
      p.max_position_error = summary.max_position_error_in_window;
      p.max_velocity_error = summary.max_velocity_error_in_window;
      std::vector<double> v(run.t.size()), v_hat(run.t.size());
      for (std::size_t k = 0; k < run.t.size(); ++k) {
        v[k] = run.truth[k].qdot[0];
        v_hat[k] = run.estimate[k].qdot[0];
      }
      p.estimate_variation = total_variation_from(run.t, v_hat, config.accuracy_window_start);
      p.truth_variation = total_variation_from(run.t, v, config.accuracy_window_start);
      p.chattering_ratio = p.estimate_variation / p.truth_variation;
      p.friction = friction_estimate_error(config, run, 5.0 * config.injection_time_constant);
      if (timing_seconds > 0.0) p.ns_per_step = time_steps(config, run.samples, timing_seconds);
      study.points.push_back(p);
      e1.push_back(p.max_position_error);
      e2.push_back(p.max_velocity_error);
      fit.gamma1 = std::max(fit.gamma1, p.max_position_error / (delta * delta));
      fit.gamma2 = std::max(fit.gamma2, p.max_velocity_error / delta);
    }
    if (std::all_of(e1.begin(), e1.end(), [](double e) { return e > 0.0; })) fit.position = fit_loglog(deltas, e1);
    fit.velocity = fit_loglog(deltas, e2);
    study.fits.push_back(fit);
  }
  return study;
}

nlohmann::json to_json(const DiscretizationStudy& study) {
  nlohmann::json points = nlohmann::json::array();
  for (const DiscretizationPoint& p : study.points) {
    points.push_back({{"discretization", discretization_name(p.discretization)},
                      {"delta", p.delta},
                      {"max_position_error", p.max_position_error},
                      {"max_velocity_error", p.max_velocity_error},
                      {"estimate_variation", p.estimate_variation},
                      {"truth_variation", p.truth_variation},
                      {"chattering_ratio", p.chattering_ratio},
                      {"friction_estimate_max_error", finite_or_null(p.friction.max_abs_error)},
                      {"friction_estimate_samples", p.friction.samples},
                      {"ns_per_step", optional_json(p.ns_per_step)}});
  }
  nlohmann::json fits = nlohmann::json::array();
  for (const DiscretizationFit& f : study.fits) {
    fits.push_back({{"discretization", discretization_name(f.discretization)},
                    {"position_slope", f.position ? nlohmann::json(f.position->slope) : nlohmann::json()},
                    {"velocity_slope", f.velocity.slope},
                    {"expected_position_slope", 2.0},
                    {"expected_velocity_slope", 1.0},
                    {"gamma1", f.gamma1},
                    {"gamma2", f.gamma2}});
  }
  return {{"points", points}, {"fits", fits}};
}

}  // namespace stobench
