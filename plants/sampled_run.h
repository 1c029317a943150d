#pragma once
// Sampling a plant in closed loop: every δ the position is measured, the controller computes
// the input, and the input is held until the next sample (zero-order hold) while the truth
// integrator runs finely in between.
//
// Real sampling is imperfect, and each imperfection is an option (all off by default):
//   - the sensor (sensor.h): noise, encoder quantization, a delay of d samples, jitter of the
//     sampling instants (the samples keep their nominal times t_k = k δ; the truth is recorded
//     at the actual instants t'_k);
//   - an input disturbance Δ(t) (input_disturbance.h) added to u in the truth only:
//     the plant receives u_k + Δ(t'_k) (or u_k + M(q(t'_k)) Δ(t'_k) for an acceleration) over
//     [t'_k, t'_{k+1}), the samples record u_k.
// Model mismatch belongs to the estimators' nominal model (nominal_model.h), not to sampling.
//
// The controller is fed either the true state (as in the paper's example, so every estimator
// sees the same samples), or one estimator's output (to show the separation of Remark 1).
//
// A run given a StopRequest (stop_request.h) ends with RunStopped when the request is set.

#include <cmath>
#include <vector>

#include "stobench/estimators/estimator.h"
#include "stobench/plants/input_disturbance.h"
#include "stobench/plants/sensor.h"
#include "stobench/plants/stop_request.h"
#include "stobench/plants/truth_simulator.h"

namespace stobench {

struct SamplingOptions {
  double delta = 1e-5;    ///< sampling interval δ [s]
  double duration = 1.5;  ///< simulated time [s]; samples at t_k = k δ, k = 0..round(duration/δ)
  TruthIntegratorOptions truth{};
  SensorOptions sensor{};
  InputDisturbance disturbance{};

  void validate() const {
    require_positive(delta, "sampling.delta");
    require_positive(duration, "sampling.duration");
    require(duration >= delta, "sampling.duration (" + describe_value(duration) +
                                   ") must be at least one sampling interval delta (" + describe_value(delta) + ")");
    require(duration / delta <= 1e9, "sampling.duration / sampling.delta exceeds 1e9 samples; increase delta");
    truth.validate();
    sensor.validate();
    disturbance.validate();
  }

  long sample_count() const { return std::lround(duration / delta) + 1; }

  nlohmann::json describe() const {
    return {{"delta", delta},
            {"duration", duration},
            {"truth", truth.describe()},
            {"sensor", sensor.describe()},
            {"disturbance", disturbance.describe()}};
  }
};

template <int N>
struct SampledRun {
  std::vector<Sample<N>> samples;       ///< what an estimator is fed: t_k, y_k, u_k
  std::vector<Estimate<N>> truth;       ///< x(t'_k), at the actual sampling instants
  std::vector<double> sample_instants;  ///< t'_k (= t_k without jitter)
  std::vector<Estimate<N>> fed_back;    ///< the estimator's x̂(t_k), when the controller was fed it
};

namespace detail {

/// The sampling loop; state_for_controller(t, y, truth) returns what the controller sees, and
/// input_applied(u) tells the estimator in the loop (if any) the held input.
template <MechanicalPlant Plant, class Controller, class StateForController, class InputApplied>
SampledRun<Plant::kDim> sample_closed_loop(const Plant& plant, const Controller& controller,
                                           const Estimate<Plant::kDim>& x0, const SamplingOptions& options,
                                           StateForController&& state_for_controller, InputApplied&& input_applied,
                                           const StopRequest& stop) {
  constexpr int N = Plant::kDim;
  options.validate();
  const long count = options.sample_count();
  SampledRun<N> run;
  run.samples.reserve(count);
  run.truth.reserve(count);
  run.sample_instants.reserve(count);
  TruthSimulator<Plant> truth(plant, options.truth);
  truth.reset(0.0, x0.q, x0.qdot);
  Sensor<N> sensor(options.sensor);
  double instant = 0.0;  // t'_k
  for (long k = 0; k < count; ++k) {
    stop.check_at_sample(static_cast<std::size_t>(k));
    const double t = static_cast<double>(k) * options.delta;
    const Estimate<N> x{truth.q(), truth.qdot()};
    const Vec<N> y = sensor.measure(instant, x.q);
    const Estimate<N>& seen = state_for_controller(t, y, x);
    const Vec<N> u = controller(t, seen.q, seen.qdot);
    input_applied(u);
    run.samples.push_back({t, y, u});
    run.truth.push_back(x);
    run.sample_instants.push_back(instant);
    if (k + 1 < count) {
      const double next = static_cast<double>(k + 1) * options.delta + sensor.next_jitter(options.delta);
      // Without jitter the interval is exactly δ (not a difference of rounded instants).
      const double interval = options.sensor.jitter_fraction > 0.0 ? next - instant : options.delta;
      truth.advance(interval, u + options.disturbance.force(plant, instant, x.q));
      instant = next;
    }
  }
  return run;
}

}  // namespace detail

/// The controller is fed the true state; the samples can then be given to every estimator.
template <MechanicalPlant Plant, class Controller>
SampledRun<Plant::kDim> simulate_sampled(const Plant& plant, const Controller& controller,
                                         const Estimate<Plant::kDim>& x0, const SamplingOptions& options,
                                         const StopRequest& stop = {}) {
  return detail::sample_closed_loop(
      plant, controller, x0, options,
      [](double, const Vec<Plant::kDim>&, const Estimate<Plant::kDim>& x) -> const Estimate<Plant::kDim>& { return x; },
      [](const Vec<Plant::kDim>&) {}, stop);
}

/// The controller is fed the estimator's output, which runs inside the loop; its estimates are
/// returned in fed_back. The estimator is reset to xhat0 first.
template <MechanicalPlant Plant, class Controller, Estimator E>
SampledRun<Plant::kDim> simulate_with_estimate_feedback(const Plant& plant, const Controller& controller,
                                                        const Estimate<Plant::kDim>& x0, const SamplingOptions& options,
                                                        E& estimator, const Estimate<Plant::kDim>& xhat0,
                                                        const StopRequest& stop = {}) {
  estimator.reset(xhat0);
  std::vector<Estimate<Plant::kDim>> fed_back;
  fed_back.reserve(options.sample_count());
  SampledRun<Plant::kDim> run = detail::sample_closed_loop(
      plant, controller, x0, options,
      [&](double t, const Vec<Plant::kDim>& y, const Estimate<Plant::kDim>&) -> const Estimate<Plant::kDim>& {
        fed_back.push_back(estimator.update(t, y));
        return fed_back.back();
      },
      [&](const Vec<Plant::kDim>& u) { estimator.propagate(u); }, stop);
  run.fed_back = std::move(fed_back);
  return run;
}

}  // namespace stobench
