#pragma once
// Logs without hardware: a plant run through the sampling loop (plants/sampled_run.h: the truth
// simulator, the sensor of SamplingOptions with its noise and quantization, the input held
// between samples), written as a MotionLog, then optionally corrupted further by LogNoise:
//   y_k = Q(y_sensor,k + σ n_k) (+ s with probability p),  Q(x) = Δ round(x / Δ),  n_k ~ N(0, 1)
// from plants/random.h with an explicit seed. The logged input is the controller's, without the
// input disturbance the truth may see (a disturbance is what the identification must not know).

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "identification/log_csv.h"
#include "stobench/plants/mechanical_plant.h"
#include "stobench/plants/open_loop_inputs.h"
#include "stobench/plants/random.h"
#include "stobench/plants/sampled_run.h"

namespace stobench {

/// What is added to the positions of a log after the sensor: Gaussian noise, quantization and
/// outliers, none by default.
struct LogNoise {
  double position_std = 0.0;      ///< σ [rad]
  double quantization = 0.0;      ///< Δ [rad]; 0: none
  double outlier_fraction = 0.0;  ///< p: the share of samples with a spike
  double outlier_size = 0.0;      ///< s [rad]: a spike adds +s (a sensor glitch)
  uint64_t seed = 1;

  void validate() const;
  nlohmann::json describe() const;
};

/// The Schroeder-phased multisine (Schroeder 1970, low crest factor) of the identification
/// examples, on every joint:
///   u(t) = A Σ_{i=1..n} sin(2π i f0 t − π i (i − 1) / n) / sqrt(n / 2),
/// so that A is the RMS of u; MultisineInput's default phases are exactly these.
template <int N>
MultisineInput<N> schroeder_multisine(double rms_amplitude, double base_frequency, int components) {
  MultisineInput<N> m;
  for (int i = 1; i <= components; ++i) {
    m.amplitudes.push_back(rms_amplitude / std::sqrt(0.5 * components));
    m.frequencies.push_back(i * base_frequency);
  }
  m.validate();
  return m;
}

struct GeneratedLog {
  MotionLog log;
  std::vector<std::vector<double>> true_position;  ///< [joint][sample]
  std::vector<std::vector<double>> true_velocity;  ///< [joint][sample]
};

/// Adds the noise of `noise` to the positions of a log (joint 0 and up).
void add_position_noise(MotionLog& log, const LogNoise& noise);

/// A sampled run as a log: t_k, y_k, u_k of every joint, with the truth kept alongside.
template <int N>
GeneratedLog log_of_run(const SampledRun<N>& run, double delta) {
  GeneratedLog g;
  g.log.q.assign(N, {});
  g.log.u.assign(N, {});
  g.true_position.assign(N, {});
  g.true_velocity.assign(N, {});
  for (std::size_t k = 0; k < run.samples.size(); ++k) {
    g.log.t.push_back(run.samples[k].t);
    for (int j = 0; j < N; ++j) {
      g.log.q[j].push_back(run.samples[k].y[j]);
      g.log.u[j].push_back(run.samples[k].u[j]);
      g.true_position[j].push_back(run.truth[k].q[j]);
      g.true_velocity[j].push_back(run.truth[k].qdot[j]);
    }
  }
  g.log.step = delta;
  return g;
}

/// Simulates plant from x0 under controller (e.g. an open-loop input), through the sensor of
/// sampling, and logs it with `noise` added.
template <MechanicalPlant Plant, class Controller>
GeneratedLog generate_log(const Plant& plant, const Controller& controller, const SamplingOptions& sampling,
                          const LogNoise& noise, const Estimate<Plant::kDim>& x0 = {}) {
  noise.validate();
  GeneratedLog g = log_of_run(simulate_sampled(plant, controller, x0, sampling), sampling.delta);
  add_position_noise(g.log, noise);
  return g;
}

}  // namespace stobench
