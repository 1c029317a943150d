#pragma once
// The sign function, exact or smoothed, for any scalar type (double, ceres::Jet, ...).
// Exact: sign(0) = 0, the centre of Filippov's set-valued sign. Smoothed, wherever a derivative
// is needed (EKF Jacobians, fitting): tanh(v / width), or the rational v / sqrt(v² + width²).

#include <cmath>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {

template <typename T>
T sign(const T& v) {
  if (v > T(0)) return T(1);
  if (v < T(0)) return T(-1);
  return T(0);
}

/// A sign function chosen at run time: exact, tanh or rational, with a velocity width.
struct SignFunction {
  enum class Kind { kExact, kTanh, kRational };
  Kind kind = Kind::kExact;
  double width = 0.0;  ///< the velocity scale of the smoothing (> 0 for kTanh, kRational)

  static SignFunction exact() { return {}; }
  static SignFunction tanh(double width) { return {Kind::kTanh, width}; }
  static SignFunction rational(double width) { return {Kind::kRational, width}; }

  void validate() const {
    if (kind != Kind::kExact) require_positive(width, "sign function width");
  }

  template <typename T>
  T operator()(const T& v) const {
    using std::sqrt;
    using std::tanh;
    switch (kind) {
      case Kind::kTanh:
        return tanh(v / width);  // T divided by a double: no zero tangent
      case Kind::kRational:
        return v / sqrt(v * v + width * width);
      case Kind::kExact:
        break;
    }
    return sign(v);
  }
};

}  // namespace stobench
