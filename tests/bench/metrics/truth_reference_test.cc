#include "bench/metrics/truth_reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace stobench {
namespace {

/// A truth of `n` samples whose largest |q| is 2 and largest |q̇| is 3 (at different samples).
std::vector<Estimate<2>> truth_of(int n) {
  std::vector<Estimate<2>> truth(n);
  for (int k = 0; k < n; ++k) {
    truth[k].q = Vec<2>(0.1 * k / n, k == 1 ? -2.0 : 0.5);
    truth[k].qdot = Vec<2>(k == n - 1 ? 3.0 : -1.0, 0.25);
  }
  return truth;
}

TEST(TruthReference, HoldsTheSampleTimesAndTheDivergenceLimitOfTheTruth) {
  TruthReference reference;
  compute_truth_reference<2>([](std::size_t k) { return 0.5 + 1e-3 * k; }, truth_of(5), reference);
  ASSERT_EQ(reference.t.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(reference.t[k], 0.5 + 1e-3 * k);
  // 1e6 × (1 + max over samples and coordinates of |q|, |q̇|) = 1e6 × (1 + 3), exactly.
  EXPECT_EQ(reference.divergence_limit, kDivergenceFactor * 4.0);
}

TEST(TruthReference, ReusedForAShorterRunHoldsOnlyItsSamples) {
  TruthReference reference;
  compute_truth_reference<2>([](std::size_t k) { return 1.0 * k; }, truth_of(7), reference);
  std::vector<Estimate<2>> still(3);  // at rest at the origin: the scale is 1
  compute_truth_reference<2>([](std::size_t k) { return 2.0 * k; }, still, reference);
  EXPECT_EQ(reference.t, (std::vector<double>{0.0, 2.0, 4.0}));
  EXPECT_EQ(reference.divergence_limit, kDivergenceFactor);
}

TEST(TruthReference, HoldsTheVelocityVariationOfTheWholeRun) {
  TruthReference reference;
  compute_truth_reference<2>([](std::size_t k) { return 1.0 * k; }, truth_of(5), reference);
  // q̇_0 = −1, −1, −1, −1, 3: one step of 4; q̇_1 is constant.
  EXPECT_EQ(reference.velocity_variation, (std::vector<double>{4.0, 0.0}));
}

TEST(TruthReference, AnEstimateIsWithinTheLimitUpToItAndWhenFinite) {
  TruthReference reference;
  compute_truth_reference<2>([](std::size_t k) { return 1.0 * k; }, truth_of(4), reference);
  const double limit = reference.divergence_limit;
  Estimate<2> x = truth_of(4)[2];
  EXPECT_TRUE(within_divergence_limit(limit, x));
  x.qdot[1] = -limit;  // on the limit: within
  EXPECT_TRUE(within_divergence_limit(limit, x));
  x.qdot[1] = -std::nextafter(limit, 2 * limit);
  EXPECT_FALSE(within_divergence_limit(limit, x));
  x.qdot[1] = 0.0;
  x.q[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(within_divergence_limit(limit, x));
  x.q[0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(within_divergence_limit(limit, x));
}

}  // namespace
}  // namespace stobench
