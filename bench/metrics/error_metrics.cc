#include "bench/metrics/error_metrics.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bench/metrics/error_metrics_accumulator.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

void require_error_signal(std::span<const double> t, std::size_t error_values) {
  require(!t.empty(), "error metrics: the signal is empty");
  require(t.size() == error_values, "error metrics: " + std::to_string(t.size()) + " times but " +
                                        std::to_string(error_values) + " error values");
}

ErrorMetrics compute_error_metrics(std::span<const double> t, std::span<const double> abs_error, double band,
                                   double min_dwell) {
  ErrorMetricsAccumulator accumulator(band);
  for (double e : abs_error) accumulator.add(e);
  return accumulator.metrics(t, min_dwell);
}

double max_error_from(std::span<const double> t, std::span<const double> abs_error, double t_from) {
  require_error_signal(t, abs_error.size());
  double m = kNaN;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= t_from) m = std::isnan(m) ? abs_error[k] : std::max(m, abs_error[k]);
  }
  return m;
}

WindowErrors window_errors(std::span<const double> t, std::span<const double> abs_error, double t0, double t1) {
  require_error_signal(t, abs_error.size());
  double sum_of_squares = 0.0, max = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < t0 || t[k] > t1) continue;
    sum_of_squares += abs_error[k] * abs_error[k];
    max = std::max(max, abs_error[k]);
    ++count;
  }
  if (count == 0) return {kNaN, kNaN};
  return {std::sqrt(sum_of_squares / static_cast<double>(count)), max};
}

nlohmann::json to_json(const ErrorMetrics& m) {
  return {{"band", m.band},
          {"min_dwell", m.min_dwell},
          {"convergence_time", m.convergence_time ? nlohmann::json(*m.convergence_time) : nlohmann::json(nullptr)},
          {"converged", m.convergence_time.has_value()},
          {"peak", finite_or_null(m.peak)},
          {"max_after_convergence", finite_or_null(m.max_after_convergence)},
          {"rms_after_convergence", finite_or_null(m.rms_after_convergence)}};
}

}  // namespace stobench
