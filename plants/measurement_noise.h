#pragma once
// Additive measurement noise on the sampled position, y = q + n(t), per coordinate:
//   - Gaussian: n ~ N(0, σ²);
//   - bounded uniform: n ~ U[−b, b] (variance b²/3), the bounded noise of Levant's analysis;
//   - sinusoidal: n = ε sin(ω t + φ_j), the worst case of Levant (2003, IJC 76(9/10)), which the
//     accuracy bound of the differentiator is stated against; added to either of the above.
// Random draws come from plants/random.h with the sensor's seed.

#include <cmath>
#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/plants/random.h"

namespace stobench {

struct MeasurementNoise {
  enum class Kind { kNone, kGaussian, kUniform };
  Kind kind = Kind::kNone;
  double scale = 0.0;            ///< σ (Gaussian) or the bound b (uniform), in position units
  double sine_amplitude = 0.0;   ///< ε
  double sine_frequency = 0.0;   ///< ω [rad/s]
  double sine_phase_step = 0.0;  ///< φ_j = j · this [rad]: decorrelates the coordinates

  static MeasurementNoise gaussian(double sigma) { return {Kind::kGaussian, sigma}; }
  static MeasurementNoise uniform(double bound) { return {Kind::kUniform, bound}; }
  static MeasurementNoise sinusoid(double amplitude, double frequency) {
    return {Kind::kNone, 0.0, amplitude, frequency};
  }

  void validate() const {
    if (kind != Kind::kNone) require_positive(scale, "noise.scale");
    require_non_negative(sine_amplitude, "noise.sine_amplitude");
    require_finite(sine_frequency, "noise.sine_frequency");
    require_finite(sine_phase_step, "noise.sine_phase_step");
  }

  /// n_j(t) for coordinate j; draws from rng only for a random kind.
  double sample(double t, int j, Rng& rng) const {
    double n = 0.0;
    if (kind == Kind::kGaussian) n = scale * rng.standard_normal();
    if (kind == Kind::kUniform) n = scale * (2.0 * rng.uniform01() - 1.0);
    if (sine_amplitude > 0.0) n += sine_amplitude * std::sin(sine_frequency * t + sine_phase_step * j);
    return n;
  }

  nlohmann::json describe() const {
    const char* names[] = {"none", "gaussian", "uniform"};
    nlohmann::json j = {{"kind", names[static_cast<int>(kind)]}};
    if (kind != Kind::kNone) j["scale"] = scale;
    if (sine_amplitude > 0.0) {
      j["sine_amplitude"] = sine_amplitude;
      j["sine_frequency"] = sine_frequency;
      j["sine_phase_step"] = sine_phase_step;
    }
    return j;
  }
};

}  // namespace stobench
