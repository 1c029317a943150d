#pragma once
// The twisting controller of the paper's example (Section 4), per coordinate:
//   τ = −r1 sign(q − q_d) − r2 sign(q̇ − q̇_d),  with the reference q_d = a sin(ω t).
// The paper uses r1 = 2, r2 = 1, a = 1, ω = 1 (θd = sin t, θ̇d = cos t).

#include <cmath>
#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/sign.h"
#include "stobench/estimators/types.h"

namespace stobench {

template <int N>
struct TwistingController {
  double r1 = 2.0;
  double r2 = 1.0;
  double amplitude = 1.0;
  double omega = 1.0;

  void validate() const {
    require_positive(r1, "twisting.r1");
    require_non_negative(r2, "twisting.r2");
    require(r1 > r2, "twisting.r1 must exceed twisting.r2 (the twisting algorithm needs r1 > r2 > 0), got r1 = " +
                         describe_value(r1) + ", r2 = " + describe_value(r2));
    require_finite(amplitude, "twisting.amplitude");
    require_finite(omega, "twisting.omega");
  }

  /// The input at time t from the state the controller is fed (true or estimated).
  Vec<N> operator()(double t, const Vec<N>& q, const Vec<N>& qdot) const {
    const double q_ref = amplitude * std::sin(omega * t);
    const double qdot_ref = amplitude * omega * std::cos(omega * t);
    Vec<N> u;
    for (int j = 0; j < N; ++j) u[j] = -r1 * sign(q[j] - q_ref) - r2 * sign(qdot[j] - qdot_ref);
    return u;
  }

  nlohmann::json describe() const {
    return {{"controller", "twisting"}, {"r1", r1},      {"r2", r2}, {"reference", "amplitude*sin(omega*t)"},
            {"amplitude", amplitude},   {"omega", omega}};
  }
};

}  // namespace stobench
