#include "bench/identification/log_estimation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bench/metrics/total_variation.h"
#include "identification/zero_phase_filter.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

/// The window [t0, t1] as sample indices [begin, end).
std::pair<std::size_t, std::size_t> window_indices(const std::vector<double>& t, const ReferenceMetrics& m) {
  const auto begin = std::lower_bound(t.begin(), t.end(), m.window_start) - t.begin();
  const auto end = std::upper_bound(t.begin(), t.end(), m.window_end) - t.begin();
  return {static_cast<std::size_t>(begin), static_cast<std::size_t>(end)};
}

/// The shift s in [−max_shift, max_shift] samples that maximizes the correlation coefficient of x_k and r_{k−s} over
/// the k of [begin, end) where both are (so that every shift is judged on its own overlap, not on fewer terms).
long best_lag(const std::vector<double>& x, const std::vector<double>& r, std::size_t begin, std::size_t end,
              long max_shift) {
  long best = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  for (long s = -max_shift; s <= max_shift; ++s) {
    const long from = static_cast<long>(begin) + std::max(0L, s), to = static_cast<long>(end) + std::min(0L, s);
    double sx = 0.0, sr = 0.0, sxx = 0.0, srr = 0.0, sxr = 0.0;
    for (long k = from; k < to; ++k) {
      const double a = x[static_cast<std::size_t>(k)], b = r[static_cast<std::size_t>(k - s)];
      sx += a;
      sr += b;
      sxx += a * a;
      srr += b * b;
      sxr += a * b;
    }
    const double count = static_cast<double>(to - from);
    const double covariance = sxr - sx * sr / count;
    const double spread = std::sqrt((sxx - sx * sx / count) * (srr - sr * sr / count));
    const double value = spread > 0.0 ? covariance / spread : 0.0;
    if (value > best_value) {
      best_value = value;
      best = s;
    }
  }
  return best;
}

ReferenceMetrics reference_metrics(const std::vector<double>& t, const std::vector<std::vector<double>>& reference,
                                   const std::vector<std::vector<double>>& estimate, const LogEstimationOptions& o,
                                   double step) {
  ReferenceMetrics m;
  m.window_start = o.window ? o.window->first : t.front() + 0.1 * (t.back() - t.front());
  m.window_end = o.window ? o.window->second : t.back();
  const auto [begin, end] = window_indices(t, m);
  require(end > begin + 1, "estimate: the window [" + describe_value(m.window_start) + ", " +
                               describe_value(m.window_end) + "] s holds fewer than 2 samples of the log");
  double sum_squares = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    double e = 0.0;
    for (std::size_t j = 0; j < reference.size(); ++j) e = std::max(e, std::abs(reference[j][k] - estimate[j][k]));
    sum_squares += e * e;
    m.max = std::max(m.max, e);
  }
  m.rms = std::sqrt(sum_squares / static_cast<double>(end - begin));
  const long max_shift = std::min(static_cast<long>(std::lround(o.max_lag / step)), static_cast<long>(end - begin) / 2);
  for (std::size_t j = 0; j < reference.size(); ++j) {
    const double lag = static_cast<double>(best_lag(estimate[j], reference[j], begin, end, max_shift)) * step;
    if (j == 0 || std::abs(lag) > std::abs(m.lag)) m.lag = lag;
    const std::vector<double> r(reference[j].begin() + static_cast<long>(begin),
                                reference[j].begin() + static_cast<long>(end));
    const std::vector<double> x(estimate[j].begin() + static_cast<long>(begin),
                                estimate[j].begin() + static_cast<long>(end));
    m.chattering += total_variation_ratio(r, x, 0) / static_cast<double>(reference.size());
  }
  return m;
}

}  // namespace

nlohmann::json log_scenario(const MotionLog& log, const std::vector<std::string>& names, const IdentifiedModel& m,
                            std::optional<double> noise_std) {
  require(log.joints() == 1 && m.joints.size() == 1,
          "estimate: without --scenario a log of one joint and its identification are needed (the log has " +
              std::to_string(log.joints()) + " joints, " + m.source + " " + std::to_string(m.joints.size()) +
              "); give --scenario with the plant of an n-joint log");
  const IdentifiedJoint& joint = m.joints.front();
  nlohmann::json estimators = nlohmann::json::array();
  for (const std::string& name : names) {
    nlohmann::json e = {{"name", name}};
    if (name != "super_twisting" && name != "levant") {
      // The tuning rule with what the identification knows; the file's own gains go to the others.
      require(joint.acceleration_bound > 0.0, "estimate: " + name + " needs the log's largest |q''| (" + m.source +
                                                  ".results.joints[0].f_plus.acceleration_bound is missing; identify "
                                                  "again with this stobench)");
      e["params"] = {{"rule", "default"},
                     {"f_plus", joint.f_plus},
                     {"acceleration_bound", joint.acceleration_bound},
                     {"noise_std", noise_std.value_or(joint.position_noise)}};
      // The model the file's f+ assumes: J and σ2 q̇ known, the dry friction unknown.
      e["model"] = {{"viscous_friction", m.nominal_viscous}, {"dry_friction", false}};
    }
    estimators.push_back(std::move(e));
  }
  return {{"schema", "stobench/scenario/v1"},
          {"name", "estimate"},
          {"description", "the block identified in " + m.source + ", observed on a recorded log"},
          {"plant",
           {{"type", "mass_spring"},
            {"mass", joint.inertia},
            {"stiffness", 0.0},
            {"friction", {{"law", "coulomb_viscous"}, {"coulomb", joint.coulomb}, {"viscous", joint.viscous}}}}},
          {"initial_state", {{"q", {log.q[0].front()}}, {"qdot", {0.0}}}},
          {"controller", {{"type", "none"}}},
          {"sampling", {{"delta", log.step}, {"duration", log.t.back() - log.t.front()}}},
          {"estimators", estimators}};
}

std::vector<std::vector<double>> zero_phase_reference_velocity(const MotionLog& log, double cutoff, int order) {
  require(log.samples() > 3L * (order + 1) + 1, "estimate: the log has " + std::to_string(log.samples()) +
                                                    " samples, too few for the reference velocity's filter");
  std::vector<std::vector<double>> v;
  const double h = log.step;
  for (const std::vector<double>& q : log.q) {
    const std::vector<double> f = filtfilt(butterworth_lowpass(order, cutoff, 1.0 / h), q);
    const std::size_t n = f.size();
    std::vector<double> d(n);
    d.front() = (f[1] - f[0]) / h;
    d.back() = (f[n - 1] - f[n - 2]) / h;
    for (std::size_t k = 1; k + 1 < n; ++k) d[k] = (f[k + 1] - f[k - 1]) / (2.0 * h);
    v.push_back(std::move(d));
  }
  return v;
}

std::vector<LogEstimatorRun> estimate_on_log(const CaseSpec& c, const MotionLog& log,
                                             const std::vector<std::vector<double>>* reference,
                                             const LogEstimationOptions& o) {
  std::vector<const EstimatorSpec*> specs;
  if (o.labels.empty()) {
    for (const EstimatorSpec& e : c.estimators) specs.push_back(&e);
  }
  for (const std::string& label : o.labels) {
    const auto it = std::find_if(c.estimators.begin(), c.estimators.end(),
                                 [&](const EstimatorSpec& e) { return e.label == label; });
    if (it == c.estimators.end()) {
      std::vector<std::string> labels;
      for (const EstimatorSpec& e : c.estimators) labels.push_back(e.label);
      std::string message = "--estimators: the scenario has no estimator labelled \"" + label + "\"";
      if (auto near = closest_match(label, labels)) message += " (did you mean \"" + *near + "\"?)";
      throw std::invalid_argument(message);
    }
    specs.push_back(&*it);
  }
  require(std::abs(log.step - c.sampling.delta) <= 1e-6 * c.sampling.delta,
          "estimate: the log's median step " + describe_value(log.step) + " s is not the scenario's sampling.delta " +
              describe_value(c.sampling.delta) + " s; the estimators are discretized for the step they run at");
  require(o.input_offset.empty() || static_cast<int>(o.input_offset.size()) == log.joints(),
          "estimate: one input offset per joint expected");
  std::vector<std::vector<double>> u = log.u;
  for (std::size_t j = 0; j < o.input_offset.size(); ++j) {
    for (double& x : u[j]) x -= o.input_offset[j];
  }
  const RecordedSamples samples{.t = &log.t, .y = &log.q, .u = &u, .reference_velocity = reference};
  std::vector<LogEstimatorRun> runs;
  for (const EstimatorSpec* spec : specs) {
    RecordedEstimates e;
    try {
      e = run_on_recorded(c, *spec, samples);
    } catch (const JsonInputError&) {
      throw;
    } catch (const std::invalid_argument& error) {
      throw std::invalid_argument("estimate: " + std::string(error.what()));
    }
    LogEstimatorRun run;
    run.label = spec->label;
    run.name = spec->name;
    run.params = std::move(e.params);
    run.q_hat = std::move(e.q_hat);
    run.qdot_hat = std::move(e.qdot_hat);
    run.unknown_acceleration_hat = std::move(e.unknown_acceleration_hat);
    run.outcome = std::move(e.outcome);
    run.steps = log.samples();
    run.rejected_measurements = e.rejected_measurements;
    run.ns_per_step = e.ns_per_step;
    if (run.outcome && !run.outcome->diverged)
      run.reference = reference_metrics(log.t, *reference, run.qdot_hat, o, log.step);
    runs.push_back(std::move(run));
  }
  return runs;
}

nlohmann::json to_json(const ReferenceMetrics& m) {
  return {{"window", {m.window_start, m.window_end}},
          {"rms", m.rms},
          {"max", m.max},
          {"lag", m.lag},
          {"chattering", m.chattering}};
}

}  // namespace stobench
