#pragma once
// A plant whose position is a given signal, for differentiation benchmarks: q(t) is a sum of the
// terms of input_disturbance.h's algebra (constants c, sinusoids a sin(ω t + φ), ramps
// s (t − t0)[t ≥ t0]; steps are refused, q would jump), and q̇, q̈ are its derivatives in closed form.
// The truth is the signal itself at every instant (TruthSimulator<SignalPlant> below evaluates it,
// integrating nothing), so an estimator's errors are exact. As a mechanical plant it is M = 1 with
// no force at all: the estimators' nominal model (plant_registry.h: a mass-spring with m = 1, k = 0
// and no friction) is zero when no input is applied (controller "none").

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/types.h"
#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/input_disturbance.h"
#include "stobench/plants/truth_simulator.h"

namespace stobench {

struct SignalPlant {
  static constexpr int kDim = 1;

  std::vector<DisturbanceTerm> terms;  ///< q(t) = the sum of the terms
  double mass = 1.0;                   ///< M = 1: a SingleJointPlant (mechanical_plant.h) without forces
  CoulombViscousFriction joint_friction{};
  static constexpr double SignalPlant::*kInertia = &SignalPlant::mass;

  /// d^order q / dt^order at t, order 0 (q), 1 (q̇) or 2 (q̈).
  double derivative(double t, int order) const {
    double sum = 0.0;
    for (const DisturbanceTerm& term : terms) sum += term.derivative(t, order);
    return sum;
  }

  void validate() const {
    require(!terms.empty(), "signal.terms: give at least one term, e.g. a sinusoid");
    for (const DisturbanceTerm& term : terms) {
      term.validate();
      require(term.kind != DisturbanceTerm::Kind::kStep,
              "signal.terms: a step makes q jump (no velocity); use a ramp or a sinusoid");
    }
  }

  /// Throws unless (q0, q̇0) is the signal's state at t0 (to 1e-12 relative): the truth starts on the signal.
  void check_initial_state(double t0, const Vec<1>& q0, const Vec<1>& qdot0) const {
    const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); };
    require(near(q0[0], derivative(t0, 0)) && near(qdot0[0], derivative(t0, 1)),
            "the signal's state at t = " + describe_value(t0) + " is q = " + describe_value(derivative(t0, 0)) +
                ", qdot = " + describe_value(derivative(t0, 1)) + "; give initial_state {\"q\": [" +
                describe_value(derivative(t0, 0)) + "], \"qdot\": [" + describe_value(derivative(t0, 1)) + "]}");
  }

  /// No force: G(q) = 0.
  template <typename T>
  Vec<1, T> gravity_forces(const Vec<1, T>&) const {
    return Vec<1, T>::Zero();
  }

  nlohmann::json describe() const {
    nlohmann::json list = nlohmann::json::array();
    for (const DisturbanceTerm& term : terms) list.push_back(term.describe());
    return {{"plant", "signal"}, {"terms", list}};
  }
};

/// The truth of a signal plant: the signal in closed form at the current time; the input is ignored.
template <>
class TruthSimulator<SignalPlant> {
 public:
  static constexpr int kDim = 1;
  using V = Vec<1>;

  TruthSimulator(SignalPlant plant, TruthIntegratorOptions options) : plant_(std::move(plant)) { options.validate(); }

  void reset(double t0, const V& q0, const V& qdot0) {
    require_finite(t0, "truth.t0");
    plant_.check_initial_state(t0, q0, qdot0);
    at(t0);
  }

  void advance(double dt, const V&) {
    require_positive(dt, "truth.advance dt");
    at(t_ + dt);
  }

  double time() const { return t_; }
  const V& q() const { return q_; }
  const V& qdot() const { return qdot_; }

 private:
  void at(double t) {
    t_ = t;
    q_[0] = plant_.derivative(t, 0);
    qdot_[0] = plant_.derivative(t, 1);
  }

  SignalPlant plant_;
  double t_ = 0.0;
  V q_ = V::Zero(), qdot_ = V::Zero();
};

}  // namespace stobench
