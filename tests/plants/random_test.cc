#include "stobench/plants/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace stobench {
namespace {

TEST(Random, SplitMix64MatchesTheReferenceSequence) {
  // The first outputs of Vigna's reference splitmix64.c from state 0 (as published with
  // xoshiro's reference code and reproduced by many ports).
  uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(splitmix64(state), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(splitmix64(state), 0x06c45d188009454fULL);
  EXPECT_EQ(splitmix64(state), 0xf88bb8a8724c81ecULL);
}

TEST(Random, GoldenFirstValuesOfSeed42) {
  // Computed by an independent Python implementation of SplitMix64 seeding + xoshiro256**
  // (Python integers masked to 64 bits), not by this code: they pin the sequence on every
  // platform and standard library.
  Rng rng(42);
  EXPECT_EQ(rng.next_u64(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(rng.next_u64(), 0x6104d9866d113a7eULL);
  EXPECT_EQ(rng.next_u64(), 0xae17533239e499a1ULL);
  EXPECT_EQ(rng.next_u64(), 0xecb8ad4703b360a1ULL);
  // uniform01 is the top 53 bits of the next word times 2^-53, exactly.
  Rng a(42), b(42);
  EXPECT_EQ(a.uniform01(), static_cast<double>(b.next_u64() >> 11) * 0x1.0p-53);
}

TEST(Random, SameSeedSameSequenceDifferentSeedDifferent) {
  Rng a(7), b(7), c(8);
  bool all_equal_c = true;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    all_equal_c = all_equal_c && x == c.next_u64();
  }
  EXPECT_FALSE(all_equal_c);
}

TEST(Random, UniformAndNormalMomentsAreRight) {
  // n = 1e6 draws: the standard error of a sample mean is σ/√n, of a sample variance about
  // σ² √(2/n) (normal) or σ² √(0.8/n) (uniform, kurtosis 1.8). Tolerances are 5 standard errors,
  // so a correct generator fails with probability < 1e-6 (and the seed is fixed anyway).
  constexpr int kN = 1000000;
  Rng rng(2024);
  double su = 0, suu = 0, sn = 0, snn = 0, umin = 1, umax = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.uniform01();
    su += u;
    suu += u * u;
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    const double n = rng.standard_normal();
    sn += n;
    snn += n * n;
  }
  const double mu = su / kN, vu = suu / kN - mu * mu;
  const double mn = sn / kN, vn = snn / kN - mn * mn;
  const double se = 1.0 / std::sqrt(static_cast<double>(kN));
  EXPECT_NEAR(mu, 0.5, 5 * std::sqrt(1.0 / 12.0) * se);
  EXPECT_NEAR(vu, 1.0 / 12.0, 5 * (1.0 / 12.0) * std::sqrt(0.8) * se);
  EXPECT_NEAR(mn, 0.0, 5 * se);
  EXPECT_NEAR(vn, 1.0, 5 * std::sqrt(2.0) * se);
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
}

}  // namespace
}  // namespace stobench
