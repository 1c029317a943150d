#pragma once
// Metrics of one estimation-error signal |e(t_k)| (for n > 1, the largest coordinate's |e_j|,
// the infinity norm of Theorem 2).

#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>

namespace stobench {

struct ErrorMetrics {
  double band = 0.0;                       ///< the convergence band the metrics were computed for
  double min_dwell = 0.0;                  ///< the time the error must then stay in the band
  std::optional<double> convergence_time;  ///< first t after which |e| <= band to the end; none if never
  double peak = 0.0;                       ///< max |e| over the whole run (peaking)
  double max_after_convergence = 0.0;      ///< max |e| from convergence_time on (NaN if never converged)
  double rms_after_convergence = 0.0;      ///< RMS of e from convergence_time on (NaN if never converged)
};

/// t and abs_error are the sample times and |e(t_k)|, of equal, non-zero length; band > 0.
/// A signal counts as converged only if it then stays in the band for at least min_dwell seconds
/// to the end of the run, so that a last-moment dip into the band is not called convergence.
/// One pass over the signal (error_metrics_accumulator.h).
ErrorMetrics compute_error_metrics(std::span<const double> t, std::span<const double> abs_error, double band,
                                   double min_dwell = 0.0);

/// Throws std::invalid_argument unless there are samples, one error value per sample time.
void require_error_signal(std::span<const double> t, std::size_t error_values);

/// RMS and max of |e| over the samples with t0 <= t <= t1: defined whether or not the error converges.
struct WindowErrors {
  double rms = 0.0;
  double max = 0.0;
};

/// The WindowErrors of the samples in [t0, t1] (NaN when there are none).
WindowErrors window_errors(std::span<const double> t, std::span<const double> abs_error, double t0, double t1);

/// max |e| over the samples with t >= t_from (NaN when there are none).
double max_error_from(std::span<const double> t, std::span<const double> abs_error, double t_from);

nlohmann::json to_json(const ErrorMetrics& m);

}  // namespace stobench
