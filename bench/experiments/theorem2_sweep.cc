#include "bench/experiments/theorem2_sweep.h"

#include <algorithm>
#include <cmath>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {

LogLogFit fit_loglog(const std::vector<double>& x, const std::vector<double>& y) {
  require(x.size() == y.size() && x.size() >= 2, "log-log fit needs at least two (x, y) pairs");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    require(x[i] > 0 && y[i] > 0,
            "log-log fit needs positive values, got (" + describe_value(x[i]) + ", " + describe_value(y[i]) + ")");
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  const double n = static_cast<double>(x.size());
  const double denominator = n * sxx - sx * sx;
  require(denominator > 0, "log-log fit needs at least two distinct x values");
  LogLogFit fit;
  fit.slope = (n * sxy - sx * sy) / denominator;
  fit.intercept = (sy - fit.slope * sx) / n;
  return fit;
}

Theorem2Result run_theorem2_sweep(const PaperExampleConfig& base, const std::vector<double>& deltas) {
  require(deltas.size() >= 2, "the Theorem 2 sweep needs at least two sampling intervals");
  Theorem2Result result;
  std::vector<double> d, e1, e2;
  for (double delta : deltas) {
    PaperExampleConfig config = base;
    config.delta = delta;
    const PaperExampleSummary s = summarize(config, run_paper_example(config));
    result.points.push_back({delta, s.max_position_error_in_window, s.max_velocity_error_in_window});
    d.push_back(delta);
    e1.push_back(s.max_position_error_in_window);
    e2.push_back(s.max_velocity_error_in_window);
    result.gamma1 = std::max(result.gamma1, s.max_position_error_in_window / (delta * delta));
    result.gamma2 = std::max(result.gamma2, s.max_velocity_error_in_window / delta);
  }
  result.position_fit = fit_loglog(d, e1);
  result.velocity_fit = fit_loglog(d, e2);
  return result;
}

nlohmann::json to_json(const Theorem2Result& r) {
  nlohmann::json points = nlohmann::json::array();
  for (const Theorem2Point& p : r.points) {
    points.push_back({{"delta", p.delta},
                      {"max_position_error", p.max_position_error},
                      {"max_velocity_error", p.max_velocity_error}});
  }
  return {{"points", points},
          {"position_slope", r.position_fit.slope},
          {"velocity_slope", r.velocity_fit.slope},
          {"expected_position_slope", 2.0},
          {"expected_velocity_slope", 1.0},
          {"gamma1", r.gamma1},
          {"gamma2", r.gamma2}};
}

}  // namespace stobench
