#pragma once
// Aggregates over Monte Carlo runs: mean, standard deviation, median and the 5 % / 95 % quantiles.

#include <nlohmann/json.hpp>
#include <vector>

namespace stobench {

struct Summary {
  std::size_t count = 0;
  double mean = 0.0;
  double std_dev = 0.0;  ///< sample standard deviation (n − 1); 0 for a single value
  double median = 0.0;
  double q05 = 0.0;  ///< quantiles by linear interpolation between order statistics (type 7)
  double q95 = 0.0;
};

/// Summary of the finite values (NaNs are skipped; count says how many were used).
Summary summarize_values(std::vector<double> values);

/// The type-7 quantile (as R's default and numpy's "linear") of sorted values, p in [0, 1].
double quantile_of_sorted(const std::vector<double>& sorted, double p);

/// {count, mean, std, median, q05, q95}, or null fields when count == 0.
nlohmann::json to_json(const Summary& s);

}  // namespace stobench
