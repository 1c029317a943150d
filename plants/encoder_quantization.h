#pragma once
// An incremental encoder with N counts per revolution reads the count c = ⌊q / r⌋ of its
// resolution r = 2π / N and reports y = c r: a truncating quantizer, with error in [0, r)
// below the true angle (the usual model, e.g. Merry, van de Molengraft and Steinbuch,
// Mechatronics 2010). For linear axes the resolution is given directly.
// At a count boundary q = c r the reading is exactly c r: the floor is corrected against the
// products c r themselves, so rounding in q / r never drops a count.

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {

struct EncoderQuantization {
  double resolution = 0.0;  ///< r > 0 [position units per count]; 0 disables quantization

  static EncoderQuantization counts_per_revolution(double counts) {
    require_positive(counts, "quantization.counts_per_revolution");
    return {2.0 * std::numbers::pi / counts};
  }

  bool enabled() const { return resolution > 0.0; }

  void validate() const { require_non_negative(resolution, "quantization.resolution"); }

  /// The count c with c r <= q < (c + 1) r.
  double count(double q) const {
    double c = std::floor(q / resolution);
    if (c * resolution > q) c -= 1.0;
    if ((c + 1.0) * resolution <= q) c += 1.0;
    return c;
  }

  double quantize(double q) const { return enabled() ? count(q) * resolution : q; }

  nlohmann::json describe() const {
    nlohmann::json j = {{"resolution", resolution}};
    if (enabled()) j["counts_per_revolution"] = 2.0 * std::numbers::pi / resolution;
    return j;
  }
};

}  // namespace stobench
