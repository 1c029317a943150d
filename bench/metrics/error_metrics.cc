#include "bench/metrics/error_metrics.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void require_signal(std::span<const double> t, std::span<const double> abs_error) {
  require(!t.empty(), "error metrics: the signal is empty");
  require(t.size() == abs_error.size(), "error metrics: " + std::to_string(t.size()) + " times but " +
                                            std::to_string(abs_error.size()) + " error values");
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

ErrorMetrics compute_error_metrics(std::span<const double> t, std::span<const double> abs_error, double band,
                                   double min_dwell) {
  require_signal(t, abs_error);
  require_positive(band, "error metrics: band");
  require_non_negative(min_dwell, "error metrics: min_dwell");
  ErrorMetrics m;
  m.band = band;
  m.min_dwell = min_dwell;
  // The last sample outside the band decides convergence: everything after it stays inside.
  std::size_t first_inside = abs_error.size();
  for (std::size_t k = abs_error.size(); k-- > 0;) {
    if (!(abs_error[k] <= band)) break;  // NaN counts as outside
    first_inside = k;
  }
  for (double e : abs_error) m.peak = std::isnan(e) ? e : std::max(m.peak, e);
  if (first_inside == abs_error.size() || t.back() - t[first_inside] < min_dwell) {
    m.max_after_convergence = kNaN;
    m.rms_after_convergence = kNaN;
    return m;
  }
  m.convergence_time = t[first_inside];
  double sum_sq = 0.0;
  for (std::size_t k = first_inside; k < abs_error.size(); ++k) {
    m.max_after_convergence = std::max(m.max_after_convergence, abs_error[k]);
    sum_sq += abs_error[k] * abs_error[k];
  }
  m.rms_after_convergence = std::sqrt(sum_sq / static_cast<double>(abs_error.size() - first_inside));
  return m;
}

double max_error_from(std::span<const double> t, std::span<const double> abs_error, double t_from) {
  require_signal(t, abs_error);
  double m = kNaN;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] >= t_from) m = std::isnan(m) ? abs_error[k] : std::max(m, abs_error[k]);
  }
  return m;
}

WindowErrors window_errors(std::span<const double> t, std::span<const double> abs_error, double t0, double t1) {
  require_signal(t, abs_error);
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
