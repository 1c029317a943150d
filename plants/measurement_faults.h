#pragma once
// Faults of the measurement link, injected to test what the estimators do with samples they
// cannot trust (estimators/measurement_screen.h): each coordinate of each sample is, with
// probability p, replaced by a corrupted word:
//   nan     quiet NaN (a lost frame decoded as a float);
//   inf     +Inf or −Inf with equal probability (an overflowed conversion);
//   spike   q ± magnitude (a flipped high bit of a fixed-point word).
// The draws come from their own stream (seeded from the sensor's seed), so turning faults on
// leaves the noise and the jitter of a run as they were.

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/plants/random.h"

namespace stobench {

struct MeasurementFaults {
  enum class Kind { kNaN, kInf, kSpike };

  double probability = 0.0;  ///< p in [0, 1] per coordinate and sample; 0 disables the faults
  Kind kind = Kind::kNaN;
  double spike_magnitude = 1e12;  ///< [position unit], > 0, for kSpike

  bool enabled() const { return probability > 0.0; }

  void validate() const {
    require(std::isfinite(probability) && probability >= 0.0 && probability <= 1.0,
            "faults.probability must be in [0, 1], got " + describe_value(probability));
    require_positive(spike_magnitude, "faults.spike_magnitude");
  }

  /// The reading of one coordinate: y itself, or a corrupted word.
  double corrupt(double y, Rng& rng) const {
    if (rng.uniform01() >= probability) return y;
    switch (kind) {
      case Kind::kNaN:
        return std::numeric_limits<double>::quiet_NaN();
      case Kind::kInf:
        return rng.uniform01() < 0.5 ? -std::numeric_limits<double>::infinity()
                                     : std::numeric_limits<double>::infinity();
      case Kind::kSpike:
        return rng.uniform01() < 0.5 ? y - spike_magnitude : y + spike_magnitude;
    }
    return y;
  }

  static const char* kind_name(Kind k) { return k == Kind::kNaN ? "nan" : k == Kind::kInf ? "inf" : "spike"; }

  nlohmann::json describe() const {
    nlohmann::json j = {{"probability", probability}, {"kind", kind_name(kind)}};
    if (kind == Kind::kSpike) j["spike_magnitude"] = spike_magnitude;
    return j;
  }
};

}  // namespace stobench
