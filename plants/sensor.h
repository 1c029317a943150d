#pragma once
// The measurement pipeline of the sampling loop, from the true position at a sample instant to
// what the estimators and the controller receive:
//   y_k = Q(q(t'_k) + n(t'_k))   delayed by d samples: the loop gets y_{k−d} (y_0 while k < d),
// with the noise n (measurement_noise.h), the encoder quantizer Q (encoder_quantization.h) and
// the actual sampling instant t'_k = k δ + j_k, where the jitter j_k ~ U[−J δ, J δ] (j_0 = 0) is
// unknown to the estimators, which are given t_k = k δ.
// One 64-bit seed drives every draw, in a fixed order (jitter of the next instant, then noise of
// each coordinate), so a run is the same on any platform. Optional link faults
// (measurement_faults.h) then corrupt what the loop receives, from a stream of their own.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/estimators/types.h"
#include "stobench/plants/encoder_quantization.h"
#include "stobench/plants/measurement_faults.h"
#include "stobench/plants/measurement_noise.h"
#include "stobench/plants/random.h"

namespace stobench {

struct SensorOptions {
  MeasurementNoise noise{};
  EncoderQuantization quantization{};
  int delay_samples = 0;         ///< d >= 0
  double jitter_fraction = 0.0;  ///< J in [0, 0.5): the instants stay ordered
  MeasurementFaults faults{};
  uint64_t seed = 1;

  void validate() const {
    noise.validate();
    quantization.validate();
    faults.validate();
    require(delay_samples >= 0 && delay_samples <= 1000000,
            "sensor.delay_samples must be in [0, 1e6], got " + std::to_string(delay_samples));
    require(std::isfinite(jitter_fraction) && jitter_fraction >= 0.0 && jitter_fraction < 0.5,
            "sensor.jitter_fraction must be in [0, 0.5), got " + describe_value(jitter_fraction));
  }

  nlohmann::json describe() const {
    return {{"noise", noise.describe()},      {"quantization", quantization.describe()},
            {"delay_samples", delay_samples}, {"jitter_fraction", jitter_fraction},
            {"faults", faults.describe()},    {"seed", seed}};
  }
};

template <int N>
class Sensor {
 public:
  explicit Sensor(const SensorOptions& options)
      : options_((options.validate(), options)),
        rng_(options.seed),
        fault_rng_(~options.seed),
        delay_line_(static_cast<std::size_t>(options.delay_samples) + 1) {}

  /// The offset j_{k+1} of the next sampling instant from its nominal time, for interval delta.
  double next_jitter(double delta) {
    if (options_.jitter_fraction == 0.0) return 0.0;
    return options_.jitter_fraction * delta * (2.0 * rng_.uniform01() - 1.0);
  }

  /// Measures q at the actual instant t and returns what the loop receives now (delayed).
  Vec<N> measure(double t, const Vec<N>& q) {
    Vec<N> y;
    for (int j = 0; j < N; ++j) y[j] = options_.quantization.quantize(q[j] + options_.noise.sample(t, j, rng_));
    // A ring of d + 1 slots: the slot written now is read again d samples later, when it is the
    // slot after the one written then; until then the loop gets y_0, in slot 0. The slots advance
    // by a comparison, not a division.
    delay_line_[next_slot_] = y;
    next_slot_ = next_slot_ + 1 == delay_line_.size() ? 0 : next_slot_ + 1;
    if (measured_ < delay_line_.size()) ++measured_;
    Vec<N> received = delay_line_[measured_ < delay_line_.size() ? 0 : next_slot_];
    if (options_.faults.enabled()) {
      for (int j = 0; j < N; ++j) received[j] = options_.faults.corrupt(received[j], fault_rng_);
    }
    return received;
  }

  const SensorOptions& options() const { return options_; }

 private:
  SensorOptions options_;
  Rng rng_;
  Rng fault_rng_;  ///< the faults' own stream, seeded with the complement of the seed
  std::vector<Vec<N>> delay_line_;
  std::size_t next_slot_ = 0;  ///< the slot the next measurement is written to
  std::size_t measured_ = 0;   ///< the measurements so far, counted up to the d + 1 slots
};

}  // namespace stobench
