#pragma once
// Open-loop inputs, with the controller signature u = input(t, q, q̇) (the state is ignored), so
// the sampling loop holds them like any controller (zero-order hold). The same u on every joint.
//   step:      u(t) = u0 + A · [t >= t0]
//   chirp:     u(t) = A sin(2π (f0 t + (f1 − f0) t² / (2T))), a linear sweep from f0 to f1 Hz
//              over [0, T], then held at f1 (instantaneous frequency f0 + (f1 − f0) t / T);
//   multisine: u(t) = Σ_i A_i sin(2π f_i t + φ_i) (phases e.g. Schroeder's, IEEE TIT 1970, to keep
//              the crest factor low).
//   ramp:      u(t) = u0 + s t (the sample-alignment tests use it).

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/types.h"

namespace stobench {

template <int N>
struct StepInput {
  double offset = 0.0;     ///< u0
  double amplitude = 1.0;  ///< A
  double step_time = 0.0;  ///< t0 [s]

  void validate() const {
    require_finite(offset, "step.offset");
    require_finite(amplitude, "step.amplitude");
    require_finite(step_time, "step.step_time");
  }
  Vec<N> operator()(double t, const Vec<N>&, const Vec<N>&) const {
    return Vec<N>::Constant(offset + (t >= step_time ? amplitude : 0.0));
  }
  nlohmann::json describe() const {
    return {{"input", "step"}, {"offset", offset}, {"amplitude", amplitude}, {"step_time", step_time}};
  }
};

template <int N>
struct RampInput {
  double offset = 0.0;  ///< u0
  double slope = 1.0;   ///< s [per second]

  void validate() const {
    require_finite(offset, "ramp.offset");
    require_finite(slope, "ramp.slope");
  }
  Vec<N> operator()(double t, const Vec<N>&, const Vec<N>&) const { return Vec<N>::Constant(offset + slope * t); }
  nlohmann::json describe() const { return {{"input", "ramp"}, {"offset", offset}, {"slope", slope}}; }
};

template <int N>
struct ChirpInput {
  double amplitude = 1.0;        ///< A
  double start_frequency = 0.1;  ///< f0 [Hz]
  double end_frequency = 10.0;   ///< f1 [Hz]
  double sweep_time = 10.0;      ///< T [s]

  void validate() const {
    require_finite(amplitude, "chirp.amplitude");
    require_non_negative(start_frequency, "chirp.start_frequency");
    require_non_negative(end_frequency, "chirp.end_frequency");
    require_positive(sweep_time, "chirp.sweep_time");
  }
  Vec<N> operator()(double t, const Vec<N>&, const Vec<N>&) const {
    const double rate = (end_frequency - start_frequency) / sweep_time;
    // The phase is continuous at T: after the sweep it advances at f1.
    const double tc = std::min(t, sweep_time);
    const double phase = start_frequency * tc + 0.5 * rate * tc * tc + end_frequency * (t - tc);
    return Vec<N>::Constant(amplitude * std::sin(2.0 * std::numbers::pi * phase));
  }
  nlohmann::json describe() const {
    return {{"input", "chirp"},
            {"amplitude", amplitude},
            {"start_frequency", start_frequency},
            {"end_frequency", end_frequency},
            {"sweep_time", sweep_time}};
  }
};

template <int N>
struct MultisineInput {
  std::vector<double> amplitudes{};   ///< A_i
  std::vector<double> frequencies{};  ///< f_i [Hz]
  std::vector<double> phases{};       ///< φ_i [rad]; empty: Schroeder phases −π i (i + 1) / K

  void validate() const {
    require(!amplitudes.empty(), "multisine.amplitudes must not be empty");
    require(frequencies.size() == amplitudes.size(),
            "multisine.frequencies must have as many entries as multisine.amplitudes (" +
                std::to_string(amplitudes.size()) + "), got " + std::to_string(frequencies.size()));
    require(phases.empty() || phases.size() == amplitudes.size(),
            "multisine.phases must be empty or have as many entries as multisine.amplitudes");
    for (double a : amplitudes) require_finite(a, "multisine.amplitudes[i]");
    for (double f : frequencies) require_non_negative(f, "multisine.frequencies[i]");
    for (double p : phases) require_finite(p, "multisine.phases[i]");
  }
  double phase(std::size_t i) const {
    if (!phases.empty()) return phases[i];
    const double k = static_cast<double>(amplitudes.size());
    return -std::numbers::pi * static_cast<double>(i) * static_cast<double>(i + 1) / k;
  }
  Vec<N> operator()(double t, const Vec<N>&, const Vec<N>&) const {
    double u = 0.0;
    for (std::size_t i = 0; i < amplitudes.size(); ++i) {
      u += amplitudes[i] * std::sin(2.0 * std::numbers::pi * frequencies[i] * t + phase(i));
    }
    return Vec<N>::Constant(u);
  }
  nlohmann::json describe() const {
    return {{"input", "multisine"}, {"amplitudes", amplitudes}, {"frequencies", frequencies}, {"phases", phases}};
  }
};

}  // namespace stobench
