// Zero-phase filters (identification/zero_phase_filter.h) against what their designs guarantee:
// the gains of the prototypes at DC, at the cutoff and at Nyquist, zero phase, and signals a
// forward-backward low-pass must pass unchanged.

#include "identification/zero_phase_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace stobench {
namespace {

// Rounding of the design (a few dozen operations on O(1) numbers) and of the gain's evaluation.
constexpr double kDesign = 1e-12;

std::vector<double> sampled(long n, double (*f)(double)) {
  std::vector<double> x(n);
  for (long k = 0; k < n; ++k) x[k] = f(k * 1e-3);
  return x;
}

TEST(ZeroPhaseFilter, ButterworthIsFlatAtDcHalfPowerAtTheCutoffAndZeroAtNyquist) {
  for (const int order : {2, 4, 8}) {
    const SecondOrderSections f = butterworth_lowpass(order, 100.0, 1000.0);
    ASSERT_EQ(f.size(), static_cast<std::size_t>(order / 2));
    EXPECT_NEAR(gain_at(f, 0.0, 1000.0), 1.0, kDesign) << order;
    EXPECT_NEAR(gain_at(f, 100.0, 1000.0), 1.0 / std::sqrt(2.0), kDesign) << order;  // prewarped
    EXPECT_NEAR(gain_at(f, 500.0, 1000.0), 0.0, kDesign) << order;
    double previous = 1.0 + kDesign;  // and monotone in between (maximally flat)
    for (double hz = 0.0; hz <= 500.0; hz += 5.0) {
      EXPECT_LE(gain_at(f, hz, 1000.0), previous + kDesign) << order << " at " << hz;
      previous = gain_at(f, hz, 1000.0);
    }
  }
}

TEST(ZeroPhaseFilter, ChebyshevRipplesWithinItsBandAndMeetsItsEdgeAtTheCutoff) {
  const double ripple = 0.05, floor = 1.0 / std::sqrt(std::pow(10.0, ripple / 10.0));  // 1/√(1 + ε²)
  const SecondOrderSections f = chebyshev1_lowpass(8, ripple, 40.0, 1000.0);
  EXPECT_NEAR(gain_at(f, 0.0, 1000.0), floor, kDesign);  // even order: the band's floor at DC
  EXPECT_NEAR(gain_at(f, 40.0, 1000.0), floor, kDesign);
  for (double hz = 0.0; hz <= 40.0; hz += 0.5) {
    EXPECT_GE(gain_at(f, hz, 1000.0), floor - kDesign) << hz;
    EXPECT_LE(gain_at(f, hz, 1000.0), 1.0 + kDesign) << hz;
  }
  // Order 8 falls like ω⁻⁸ beyond the edge: by 2× it is far below the band.
  EXPECT_LT(gain_at(f, 80.0, 1000.0), 1e-3);
}

TEST(ZeroPhaseFilter, ForwardBackwardKeepsConstantsRampsAndThePhaseOfASine) {
  const SecondOrderSections f = butterworth_lowpass(4, 100.0, 1000.0);
  const long n = 2000;
  // A constant: exactly, to the ends (each pass starts in its steady state).
  for (const double y : filtfilt(f, std::vector<double>(n, 3.25))) EXPECT_NEAR(y, 3.25, kDesign);
  // A ramp: unchanged once the start-up transients (poles of modulus < 0.7, so below 1e-12 after
  // 100 samples) have died: a symmetric response with unit DC gain passes every line.
  const std::vector<double> ramp = sampled(n, [](double t) { return 0.5 - 2.0 * t; });
  const std::vector<double> ramp_out = filtfilt(f, ramp);
  for (long k = 100; k < n - 100; ++k) EXPECT_NEAR(ramp_out[k], ramp[k], 1e-11) << k;
  // A sine at 30 Hz: scaled by |H|², with no delay (a delay of one sample would be an error of
  // 2π 30 δ ≈ 0.19 of the amplitude).
  const std::vector<double> sine = sampled(n, [](double t) { return std::sin(2.0 * std::numbers::pi * 30.0 * t); });
  const std::vector<double> sine_out = filtfilt(f, sine);
  const double h2 = std::pow(gain_at(f, 30.0, 1000.0), 2);
  for (long k = 100; k < n - 100; ++k) EXPECT_NEAR(sine_out[k], h2 * sine[k], 1e-9) << k;
}

TEST(ZeroPhaseFilter, DecimateKeepsEveryRthSampleOfTheLowPassedSignal) {
  const long n = 6001;
  const std::vector<double> x = sampled(n, [](double t) { return std::cos(2.0 * std::numbers::pi * 5.0 * t); });
  const std::vector<double> y = decimate(x, 10);
  ASSERT_EQ(y.size(), 601u);  // samples 0, 10, ..., 6000
  // 5 Hz is inside the anti-aliasing filter's band (40 Hz at 1 kHz / 10): |H|² of its ripple. Its
  // poles lie close to the unit circle (order 8, cutoff 0.04 of the sampling rate): the start-up
  // transients take about 1000 samples (100 kept ones) to fall below 1e-9 (measured: 1.4e-11).
  const double h2 = std::pow(gain_at(chebyshev1_lowpass(8, 0.05, 40.0, 1000.0), 5.0, 1000.0), 2);
  for (std::size_t i = 100; i + 100 < y.size(); ++i) EXPECT_NEAR(y[i], h2 * x[10 * i], 1e-9) << i;
}

TEST(ZeroPhaseFilter, BadDesignsAndShortSignalsAreRefusedByName) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message([] { butterworth_lowpass(3, 100.0, 1000.0); }).find("butterworth.order must be even"),
            std::string::npos);
  EXPECT_NE(message([] { butterworth_lowpass(4, 500.0, 1000.0); }).find("butterworth.cutoff must be in (0, sampling"),
            std::string::npos);
  EXPECT_NE(message([] { chebyshev1_lowpass(8, 0.0, 40.0, 1000.0); }).find("chebyshev1.ripple must be > 0 dB"),
            std::string::npos);
  EXPECT_NE(message([] {
              filtfilt(butterworth_lowpass(4, 100.0, 1000.0), std::vector<double>(15, 1.0));
            }).find("filtfilt: the signal has 15 samples; the filter's edges need more than 15"),
            std::string::npos);
}

}  // namespace
}  // namespace stobench
