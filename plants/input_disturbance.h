#pragma once
// An input disturbance Δ(t), unknown to the observers, added to the controller's input in the
// truth only. On each joint j, Δ_j(t) is a sum of terms
//   constant c;  sinusoid a sin(ω t + φ);  step h·[t ≥ t0];  ramp s·(t − t0)·[t ≥ t0],
// and it enters as a force/torque (τ_applied = u + Δ) or as an acceleration
// (τ_applied = u + M(q) Δ, so q̈ changes by Δ wherever the plant is). In the paper's model (2) it is
// part of the uncertainty ξ, so it enters the bound f+ of condition (5).
// The sampling loop evaluates Δ (and M(q)) at each sample instant and holds it with the input
// (zero-order hold), so the truth sees a piecewise-constant Δ at the sampling rate.

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/plants/mechanical_plant.h"

namespace stobench {

struct DisturbanceTerm {
  enum class Kind { kConstant, kSinusoid, kStep, kRamp };
  Kind kind = Kind::kConstant;
  double amplitude = 0.0;  ///< constant: c; sinusoid: a; step: h; ramp: s (per second)
  double frequency = 0.0;  ///< sinusoid: ω [rad/s]
  double phase = 0.0;      ///< sinusoid: φ [rad]
  double time = 0.0;       ///< step and ramp: t0 [s]

  static DisturbanceTerm constant(double c) { return {.kind = Kind::kConstant, .amplitude = c}; }
  static DisturbanceTerm sinusoid(double a, double omega, double phi = 0.0) {
    return {.kind = Kind::kSinusoid, .amplitude = a, .frequency = omega, .phase = phi};
  }
  static DisturbanceTerm step(double h, double t0) { return {.kind = Kind::kStep, .amplitude = h, .time = t0}; }
  static DisturbanceTerm ramp(double s, double t0) { return {.kind = Kind::kRamp, .amplitude = s, .time = t0}; }

  double operator()(double t) const { return derivative(t, 0); }

  /// d^order/dt^order of the term at t, order 0, 1 or 2 (a step's and a ramp's on either side of t0).
  double derivative(double t, int order) const {
    switch (kind) {
      case Kind::kSinusoid: {
        const double angle = frequency * t + phase;
        if (order == 0) return amplitude * std::sin(angle);
        if (order == 1) return amplitude * frequency * std::cos(angle);
        return -amplitude * frequency * frequency * std::sin(angle);
      }
      case Kind::kStep:
        return order == 0 && t >= time ? amplitude : 0.0;
      case Kind::kRamp:
        if (t < time || order == 2) return 0.0;
        return order == 0 ? amplitude * (t - time) : amplitude;
      case Kind::kConstant:
        break;
    }
    return order == 0 ? amplitude : 0.0;
  }

  void validate() const {
    require_finite(amplitude, "disturbance term amplitude");
    require_finite(frequency, "disturbance term frequency");
    require_finite(phase, "disturbance term phase");
    require_finite(time, "disturbance term time");
  }

  nlohmann::json describe() const {
    switch (kind) {
      case Kind::kSinusoid:
        return {{"kind", "sinusoid"}, {"amplitude", amplitude}, {"frequency", frequency}, {"phase", phase}};
      case Kind::kStep:
        return {{"kind", "step"}, {"height", amplitude}, {"time", time}};
      case Kind::kRamp:
        return {{"kind", "ramp"}, {"slope", amplitude}, {"time", time}};
      case Kind::kConstant:
        break;
    }
    return {{"kind", "constant"}, {"value", amplitude}};
  }
};

/// Δ_j(t) of one joint: the sum of its terms, entering as a force/torque or as an acceleration.
struct JointDisturbance {
  std::vector<DisturbanceTerm> terms;
  bool as_acceleration = false;

  double operator()(double t) const {
    double sum = 0.0;
    for (const DisturbanceTerm& term : terms) sum += term(t);
    return sum;
  }

  nlohmann::json describe() const {
    nlohmann::json list = nlohmann::json::array();
    for (const DisturbanceTerm& term : terms) list.push_back(term.describe());
    return {{"enters_as", as_acceleration ? "acceleration" : "force"}, {"terms", list}};
  }
};

struct InputDisturbance {
  /// None when empty; one entry: the same on every joint; otherwise one per joint.
  std::vector<JointDisturbance> joints;

  void validate() const {
    for (const JointDisturbance& d : joints) {
      for (const DisturbanceTerm& term : d.terms) term.validate();
    }
  }

  /// The force/torque added to the plant's input at time t in position q.
  template <MechanicalPlant Plant>
  Vec<Plant::kDim> force(const Plant& plant, double t, const Vec<Plant::kDim>& q) const {
    constexpr int N = Plant::kDim;
    Vec<N> force = Vec<N>::Zero();
    if (joints.empty()) return force;
    if (joints.size() != 1 && joints.size() != static_cast<std::size_t>(N)) joint_count_error(N);
    Vec<N> acceleration = Vec<N>::Zero();
    bool any_acceleration = false;
    for (int j = 0; j < N; ++j) {
      const JointDisturbance& d = joints[joints.size() == 1 ? 0 : static_cast<std::size_t>(j)];
      (d.as_acceleration ? acceleration : force)[j] = d(t);
      any_acceleration = any_acceleration || d.as_acceleration;
    }
    if (any_acceleration) force += mass_matrix(plant, q) * acceleration;
    return force;
  }

  nlohmann::json describe() const {
    nlohmann::json list = nlohmann::json::array();
    for (const JointDisturbance& d : joints) list.push_back(d.describe());
    return list;
  }

 private:
  // Out of line: g++ 12 sees a false array bound in the message's concatenation inlined into force().
  [[noreturn, gnu::noinline]] void joint_count_error(int n) const {
    throw std::invalid_argument("disturbance: expected one joint's terms or " + std::to_string(n) + ", got " +
                                std::to_string(joints.size()));
  }
};

}  // namespace stobench
