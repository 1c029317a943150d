#pragma once
// Theorem 2 of the paper, measured: after convergence the Euler observer (9) keeps
// max |e1| <= γ1 δ² and max |e2| <= γ2 δ. The paper's example is run at each δ; the maxima over
// the accuracy window are fitted on log-log axes (slopes near 2 and 1 confirm the orders), and
// γ1, γ2 are the smallest constants that bound every measured point.

#include <nlohmann/json.hpp>
#include <vector>

#include "bench/experiments/paper_example.h"

namespace stobench {

struct LogLogFit {
  double slope = 0.0;
  double intercept = 0.0;  ///< log(y) ≈ intercept + slope log(x)
};

/// Least-squares line through (log x_i, log y_i); needs >= 2 points, all x_i, y_i > 0.
LogLogFit fit_loglog(const std::vector<double>& x, const std::vector<double>& y);

struct Theorem2Point {
  double delta = 0.0;
  double max_position_error = 0.0;  ///< max |e1| over the accuracy window
  double max_velocity_error = 0.0;  ///< max |e2| over the accuracy window
};

struct Theorem2Result {
  std::vector<Theorem2Point> points;
  LogLogFit position_fit;  ///< expected slope 2
  LogLogFit velocity_fit;  ///< expected slope 1
  double gamma1 = 0.0;     ///< max over δ of max|e1| / δ²
  double gamma2 = 0.0;     ///< max over δ of max|e2| / δ
};

/// The paper's example (base) at each δ in deltas (at least two, all > 0).
Theorem2Result run_theorem2_sweep(const PaperExampleConfig& base, const std::vector<double>& deltas);

nlohmann::json to_json(const Theorem2Result& result);

}  // namespace stobench
