#include "bench/metrics/statistics.h"

#include <algorithm>
#include <cmath>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {

double quantile_of_sorted(const std::vector<double>& sorted, double p) {
  require(!sorted.empty(), "quantile of an empty set");
  require(p >= 0.0 && p <= 1.0, "quantile level must lie in [0, 1], got " + describe_value(p));
  const double h = p * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Summary summarize_values(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  Summary s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.count);
  if (s.count > 1) {
    double sq = 0.0;
    for (double v : values) sq += (v - s.mean) * (v - s.mean);
    s.std_dev = std::sqrt(sq / static_cast<double>(s.count - 1));
  }
  s.median = quantile_of_sorted(values, 0.5);
  s.q05 = quantile_of_sorted(values, 0.05);
  s.q95 = quantile_of_sorted(values, 0.95);
  return s;
}

nlohmann::json to_json(const Summary& s) {
  if (s.count == 0) {
    return {{"count", 0}, {"mean", nullptr}, {"std", nullptr}, {"median", nullptr}, {"q05", nullptr}, {"q95", nullptr}};
  }
  return {{"count", s.count},   {"mean", s.mean}, {"std", s.std_dev},
          {"median", s.median}, {"q05", s.q05},   {"q95", s.q95}};
}

}  // namespace stobench
