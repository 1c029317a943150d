#pragma once
// What every estimator does with a measurement it cannot trust (a fault of the sensor or of the
// link: a NaN or ±Inf word, or a wildly out-of-range value).
//
// Policy, the same for every estimator of estimators/: a sample y_k is rejected when one of its
// coordinates is not finite or exceeds kMeasurementLimit in magnitude. A rejected sample is never
// used: the estimator skips its correction and only predicts with its model (each update() says
// how), so its state stays finite, and the count of rejected samples is kept for the results
// tables (bench/study/cell_runner.h). The alternative policy, stopping the run with an error, belongs to
// the caller, who can read the count after every step.
//
// kMeasurementLimit is 1e9 in the position's unit (rad or m): no joint or encoder reads that, so
// such a value is a corrupted word, not a position, and a linear observer's correction of it
// (gain × 1e9 and more) would leave nothing of the estimate.

#include "stobench/estimators/types.h"

namespace stobench {

class MeasurementScreen {
 public:
  static constexpr double kMeasurementLimit = 1e9;

  /// True when y may be used; otherwise counts it as rejected. NaN fails the comparison, ±Inf
  /// exceeds the limit: one test covers the three faults.
  template <int N>
  bool accepts(const Vec<N>& y) {
    if ((y.array().abs() <= kMeasurementLimit).all()) return true;
    ++rejected_;
    return false;
  }

  /// Samples rejected since the last clear() (an estimator clears it in reset()).
  long rejected() const { return rejected_; }
  void clear() { rejected_ = 0; }

 private:
  long rejected_ = 0;
};

}  // namespace stobench
