#include "stobench/plants/sensor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace stobench {
namespace {

using ::testing::HasSubstr;

/// Sample mean and variance of the noise the sensor adds to a zero position.
struct Moments {
  double mean, variance, min, max;
};
Moments noise_moments(const SensorOptions& options, int n) {
  Sensor<2> sensor(options);
  double s = 0, ss = 0, lo = 1e300, hi = -1e300;
  for (int k = 0; k < n; ++k) {
    const Vec<2> y = sensor.measure(k * 1e-3, Vec<2>::Zero());
    for (int j = 0; j < 2; ++j) {
      s += y[j];
      ss += y[j] * y[j];
      lo = std::min(lo, y[j]);
      hi = std::max(hi, y[j]);
    }
  }
  const double m = s / (2 * n);
  return {m, ss / (2 * n) - m * m, lo, hi};
}

TEST(Sensor, GaussianNoiseHasItsMeanAndVariance) {
  // 4e5 draws; tolerances are 5 standard errors (σ/√n for the mean, σ²√(2/n) for the variance).
  constexpr int kN = 200000;
  const double sigma = 1e-3;
  const Moments m = noise_moments({.noise = MeasurementNoise::gaussian(sigma), .seed = 11}, kN);
  const double se = 1.0 / std::sqrt(2.0 * kN);
  EXPECT_NEAR(m.mean, 0.0, 5 * sigma * se);
  EXPECT_NEAR(m.variance, sigma * sigma, 5 * sigma * sigma * std::sqrt(2.0) * se);
}

TEST(Sensor, UniformNoiseIsBoundedWithVarianceBSquaredOverThree) {
  // Variance b²/3; its standard error is b²√(0.8/n)/3 (kurtosis 1.8). 5 standard errors.
  constexpr int kN = 200000;
  const double b = 2e-3;
  const Moments m = noise_moments({.noise = MeasurementNoise::uniform(b), .seed = 12}, kN);
  const double se = 1.0 / std::sqrt(2.0 * kN);
  EXPECT_NEAR(m.mean, 0.0, 5 * b / std::sqrt(3.0) * se);
  EXPECT_NEAR(m.variance, b * b / 3.0, 5 * (b * b / 3.0) * std::sqrt(0.8) * se);
  EXPECT_GE(m.min, -b);
  EXPECT_LE(m.max, b);
  EXPECT_LT(m.min, -0.999 * b);  // the whole interval is used
  EXPECT_GT(m.max, 0.999 * b);
}

TEST(Sensor, SinusoidalNoiseIsDeterministic) {
  MeasurementNoise noise = MeasurementNoise::sinusoid(1e-3, 50.0);
  noise.sine_phase_step = 0.5;
  Sensor<2> sensor({.noise = noise});
  for (int k = 0; k < 100; ++k) {
    const double t = k * 1e-3;
    const Vec<2> y = sensor.measure(t, Vec<2>(1.0, 2.0));
    EXPECT_DOUBLE_EQ(y[0], 1.0 + 1e-3 * std::sin(50.0 * t));
    EXPECT_DOUBLE_EQ(y[1], 2.0 + 1e-3 * std::sin(50.0 * t + 0.5));
  }
}

TEST(Quantization, ExactAtCountBoundariesAndTruncatingBetween) {
  const EncoderQuantization encoder = EncoderQuantization::counts_per_revolution(4096);
  const double r = 2.0 * std::numbers::pi / 4096;
  EXPECT_EQ(encoder.resolution, r);
  for (int c = -5000; c <= 5000; c += 7) {
    const double boundary = c * r;
    EXPECT_EQ(encoder.quantize(boundary), boundary) << c;                           // exactly on a count
    EXPECT_EQ(encoder.quantize(std::nextafter(boundary, -1e9)), (c - 1) * r) << c;  // just below
    EXPECT_EQ(encoder.quantize(boundary + 0.5 * r), boundary) << c;                 // mid-count
  }
  // The error is in [0, r) everywhere.
  for (int i = 0; i < 10000; ++i) {
    const double q = -3.0 + 6.0 * i / 10000.0 + 1e-7;
    const double e = q - encoder.quantize(q);
    EXPECT_GE(e, 0.0);
    EXPECT_LT(e, r);
  }
}

TEST(Sensor, DelayReturnsTheMeasurementOfDSamplesAgo) {
  for (int d : {0, 1, 3}) {  // the ring of d + 1 slots goes round several times
    Sensor<1> sensor({.delay_samples = d});
    for (int k = 0; k < 20; ++k) {
      const Vec<1> y = sensor.measure(k, Vec<1>(10.0 + k));
      EXPECT_EQ(y[0], 10.0 + std::max(0, k - d)) << "d = " << d << ", k = " << k;
    }
  }
}

TEST(Sensor, RejectsBadOptionsNamingTheParameter) {
  const auto message = [](const SensorOptions& o) {
    try {
      o.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_THAT(message({.noise = MeasurementNoise::gaussian(-1.0)}), HasSubstr("noise.scale"));
  EXPECT_THAT(message({.quantization = {.resolution = -1.0}}), HasSubstr("quantization.resolution"));
  EXPECT_THAT(message({.delay_samples = -1}), HasSubstr("sensor.delay_samples"));
  EXPECT_THAT(message({.jitter_fraction = 0.5}), HasSubstr("sensor.jitter_fraction"));
  EXPECT_THROW(EncoderQuantization::counts_per_revolution(0.0), std::invalid_argument);
  EXPECT_EQ(message({}), "no throw");
}

TEST(SensorFaults, CorruptAFractionPOfTheReadingsAndLeaveTheOthersAsWithoutFaults) {
  // 2e5 readings of 2 coordinates at p = 0.01: the corrupted count is within 5 binomial standard
  // deviations of n p, and every other reading is bit-identical to the fault-free sensor's (the
  // faults draw from their own stream).
  constexpr int kN = 100000;
  constexpr double kP = 0.01;
  const SensorOptions clean{.noise = MeasurementNoise::gaussian(1e-3), .seed = 5};
  for (const MeasurementFaults::Kind kind :
       {MeasurementFaults::Kind::kNaN, MeasurementFaults::Kind::kInf, MeasurementFaults::Kind::kSpike}) {
    SensorOptions faulty = clean;
    faulty.faults = {.probability = kP, .kind = kind, .spike_magnitude = 1e12};
    Sensor<2> a(clean), b(faulty);
    long corrupted = 0;
    for (int k = 0; k < kN; ++k) {
      const Vec<2> q(std::sin(k * 1e-3), 0.5);
      const Vec<2> ya = a.measure(k * 1e-3, q), yb = b.measure(k * 1e-3, q);
      for (int j = 0; j < 2; ++j) {
        if (ya[j] == yb[j]) continue;
        ++corrupted;
        if (kind == MeasurementFaults::Kind::kNaN) {
          EXPECT_TRUE(std::isnan(yb[j]));
        } else if (kind == MeasurementFaults::Kind::kInf) {
          EXPECT_TRUE(std::isinf(yb[j]));
        } else {
          EXPECT_EQ(std::abs(yb[j] - ya[j]), 1e12);
        }
      }
    }
    const double n = 2.0 * kN, sd = std::sqrt(n * kP * (1 - kP));
    EXPECT_NEAR(static_cast<double>(corrupted), n * kP, 5 * sd) << MeasurementFaults::kind_name(kind);
  }
  SensorOptions bad = clean;
  bad.faults.probability = 1.5;
  EXPECT_THAT([&] { Sensor<1> s(bad); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("faults.probability")));
}

}  // namespace
}  // namespace stobench
