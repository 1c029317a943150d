#pragma once
// An input disturbance Δ(t) added to the controller's torque on every joint, unknown to the
// observers: τ_applied = u + Δ(t) with Δ(t) = b + a sin(ω t). In the paper's model (2) it is part
// of the uncertainty ξ, so it enters the bound f+ of condition (5) through |Δ| / M.
// The sampling loop evaluates Δ at each sample instant and holds it with the input (zero-order
// hold), so the truth sees a piecewise-constant Δ at the sampling rate.

#include <cmath>
#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {

struct InputDisturbance {
  double bias = 0.0;       ///< b
  double amplitude = 0.0;  ///< a
  double frequency = 0.0;  ///< ω [rad/s]

  void validate() const {
    require_finite(bias, "disturbance.bias");
    require_non_negative(amplitude, "disturbance.amplitude");
    require_finite(frequency, "disturbance.frequency");
  }

  double operator()(double t) const { return bias + amplitude * std::sin(frequency * t); }

  /// sup |Δ(t)|, for the bound f+.
  double bound() const { return std::abs(bias) + amplitude; }

  nlohmann::json describe() const { return {{"bias", bias}, {"amplitude", amplitude}, {"frequency", frequency}}; }
};

}  // namespace stobench
