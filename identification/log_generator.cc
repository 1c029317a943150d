#include "identification/log_generator.h"

#include "stobench/estimators/parameter_checks.h"

namespace stobench {

void LogNoise::validate() const {
  require_non_negative(position_std, "noise.position_std");
  require_non_negative(quantization, "noise.quantization");
  require(std::isfinite(outlier_fraction) && outlier_fraction >= 0.0 && outlier_fraction <= 1.0,
          "noise.outlier_fraction must lie in [0, 1], got " + describe_value(outlier_fraction));
  require_finite(outlier_size, "noise.outlier_size");
}

nlohmann::json LogNoise::describe() const {
  return {{"position_std", position_std},
          {"quantization", quantization},
          {"outlier_fraction", outlier_fraction},
          {"outlier_size", outlier_size},
          {"seed", seed},
          {"generator", "xoshiro256** seeded by SplitMix64, Box-Muller"}};
}

void add_position_noise(MotionLog& log, const LogNoise& noise) {
  noise.validate();
  Rng rng(noise.seed);
  for (std::vector<double>& q : log.q) {
    for (double& y : q) {
      // One normal and one uniform draw per sample whatever the options, so that changing one
      // noise term leaves the others' draws unchanged.
      const double n = rng.standard_normal();
      const double spike = rng.uniform01() < noise.outlier_fraction ? noise.outlier_size : 0.0;
      y += noise.position_std * n;
      if (noise.quantization > 0.0) y = noise.quantization * std::round(y / noise.quantization);
      y += spike;
    }
  }
}

}  // namespace stobench
