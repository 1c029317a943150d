#pragma once
// The ErrorMetrics of an error signal |e(t_k)| (error_metrics.h) in one forward pass, fed sample by
// sample, so that a caller that forms the error on the fly keeps no array of it
// (estimate_metrics.h); compute_error_metrics is this pass over an array.
// The samples after convergence are those after the last one outside the band. The pass does not
// know which sample is the last one outside until the end, so the sum of squares and the max restart
// from zero at every sample outside the band: at the end they are the sum, in index order, and the
// max of the samples from the convergence index on, the same operations on the same values as a
// second pass from that index.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

#include "bench/metrics/error_metrics.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {

class ErrorMetricsAccumulator {
 public:
  explicit ErrorMetricsAccumulator(double band) : band_(band) { require_positive(band, "error metrics: band"); }

  /// Adds |e(t_k)| of the next sample k.
  void add(double abs_error) {
    peak_ = std::isnan(abs_error) ? abs_error : std::max(peak_, abs_error);
    ++count_;
    if (abs_error <= band_) {
      sum_of_squares_ += abs_error * abs_error;
      max_inside_ = std::max(max_inside_, abs_error);
    } else {  // NaN counts as outside
      first_inside_ = count_;
      sum_of_squares_ = 0.0;
      max_inside_ = 0.0;
    }
  }

  /// The index of the first sample after the last one outside the band so far (0 if none was
  /// outside; the count of samples added if the last one was).
  std::size_t first_inside() const { return first_inside_; }

  /// The metrics of the samples added, at the sample times t (one per sample); min_dwell as in
  /// compute_error_metrics.
  ErrorMetrics metrics(std::span<const double> t, double min_dwell) const {
    require_error_signal(t, count_);
    require_non_negative(min_dwell, "error metrics: min_dwell");
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    ErrorMetrics m;
    m.band = band_;
    m.min_dwell = min_dwell;
    m.peak = peak_;
    if (first_inside_ == count_ || t.back() - t[first_inside_] < min_dwell) {
      m.max_after_convergence = kNaN;
      m.rms_after_convergence = kNaN;
      return m;
    }
    m.convergence_time = t[first_inside_];
    m.max_after_convergence = max_inside_;
    m.rms_after_convergence = std::sqrt(sum_of_squares_ / static_cast<double>(count_ - first_inside_));
    return m;
  }

 private:
  double band_;
  double peak_ = 0.0;
  std::size_t count_ = 0;
  std::size_t first_inside_ = 0;
  double sum_of_squares_ = 0.0;  ///< of the samples from first_inside_ on
  double max_inside_ = 0.0;      ///< of the samples from first_inside_ on
};

}  // namespace stobench
