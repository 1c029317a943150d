#pragma once
// Checks of user-supplied parameters. A failed check throws std::invalid_argument whose message
// names the parameter, the value and what is expected, so that bad input never becomes NaN output.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "stobench/estimators/types.h"

namespace stobench {

inline void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

inline std::string describe_value(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// The checks below build their message only on failure: they run on hot paths (the truth
// integrator checks every sample interval), where formatting a number would cost more than the step.

/// value must be finite and > 0.
inline void require_positive(double value, std::string_view name) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw std::invalid_argument(std::string(name) + " must be a finite number > 0, got " + describe_value(value));
  }
}

/// value must be finite and >= 0.
inline void require_non_negative(double value, std::string_view name) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    throw std::invalid_argument(std::string(name) + " must be a finite number >= 0, got " + describe_value(value));
  }
}

/// value must be finite.
inline void require_finite(double value, std::string_view name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(name) + " must be a finite number, got " + describe_value(value));
  }
}

/// Every coordinate must be finite and > 0.
template <int N>
void require_positive(const Vec<N>& values, std::string_view name) {
  for (int j = 0; j < N; ++j) {
    if (!(std::isfinite(values[j]) && values[j] > 0.0))
      require_positive(values[j], std::string(name) + "[" + std::to_string(j) + "]");
  }
}

template <int N>
void require_finite(const Vec<N>& values, std::string_view name) {
  for (int j = 0; j < N; ++j) {
    if (!std::isfinite(values[j])) require_finite(values[j], std::string(name) + "[" + std::to_string(j) + "]");
  }
}

}  // namespace stobench
