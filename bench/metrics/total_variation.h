#pragma once
// The chattering measure of an estimate: the total variation TV(x) = Σ_k |x(t_k) − x(t_{k−1})| of
// the estimated velocity over that of the true velocity, from a given sample on. 1 is an estimate
// as smooth as the truth; larger values are chattering.

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace stobench {

/// Σ_{k = from+1}^{size−1} |x(k) − x(k−1)|, summed in index order, of the signal x read by index.
template <class Signal>
double total_variation(std::size_t size, Signal x, std::size_t from = 0) {
  double tv = 0.0;
  for (std::size_t k = from + 1; k < size; ++k) tv += std::abs(x(k) - x(k - 1));
  return tv;
}

/// TV(estimate) / TV(truth) from their total variations; 1 when neither varies, +Inf when only the
/// estimate does.
inline double variation_ratio(double truth_variation, double estimate_variation) {
  if (truth_variation == 0.0) return estimate_variation == 0.0 ? 1.0 : std::numeric_limits<double>::infinity();
  return estimate_variation / truth_variation;
}

/// The variation ratio of one coordinate's signals from index `from` on.
inline double total_variation_ratio(const std::vector<double>& truth, const std::vector<double>& estimate,
                                    std::size_t from) {
  return variation_ratio(total_variation(
                             truth.size(), [&](std::size_t k) { return truth[k]; }, from),
                         total_variation(
                             truth.size(), [&](std::size_t k) { return estimate[k]; }, from));
}

}  // namespace stobench
