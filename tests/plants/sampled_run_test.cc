// The sampling loop: zero-order hold, delay, jitter, disturbance and noise line up with the
// samples exactly.

#include "stobench/plants/sampled_run.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>

#include "stobench/plants/mass_spring.h"
#include "stobench/plants/open_loop_inputs.h"

namespace stobench {
namespace {

const MassSpring kFreeMass{.mass = 1.0};  // q̈ = u: RK4 is exact on its polynomial solutions

TEST(SampledRun, ZeroOrderHoldOfARampIsExact) {
  // u(t) = t held as u_k = k δ: q̈ = k δ on [kδ, (k+1)δ), so v(t_k) = δ² k (k − 1) / 2 and
  // q(t_k) = δ³ Σ_{i<k} [i (i − 1) / 2 + i / 2] = δ³ k (k − 1)(k − 2) / 6 + δ³ k (k − 1) / 4.
  // RK4 is exact on these cubics; tolerance 1e-12 covers rounding over 200 samples.
  const double delta = 0.01;
  const SampledRun<1> run =
      simulate_sampled(kFreeMass, RampInput<1>{}, Estimate<1>{}, {.delta = delta, .duration = 2.0});
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    const double k = static_cast<double>(i);
    EXPECT_DOUBLE_EQ(run.samples[i].t, k * delta);
    EXPECT_DOUBLE_EQ(run.samples[i].u[0], k * delta);
    EXPECT_NEAR(run.truth[i].qdot[0], delta * delta * k * (k - 1) / 2, 1e-12);
    EXPECT_NEAR(run.truth[i].q[0], delta * delta * delta * (k * (k - 1) * (k - 2) / 6 + k * (k - 1) / 4), 1e-12);
    EXPECT_EQ(run.samples[i].y[0], run.truth[i].q[0]);  // a perfect sensor
  }
}

TEST(SampledRun, DelayShiftsTheRampByExactlyDSamples) {
  // Constant velocity v0: q(t) = v0 t exactly; with a delay of d samples y_k = v0 (k − d) δ,
  // and y_0 before the first d samples: the sample alignment is exact (y_k is the truth of
  // sample k − d, compared bit for bit); the value itself carries the rounding of 400 RK4
  // additions, 1e-13.
  const double delta = 1e-3, v0 = 0.5;
  const int d = 7;
  SamplingOptions options{.delta = delta, .duration = 0.1};
  options.sensor.delay_samples = d;
  const SampledRun<1> run =
      simulate_sampled(kFreeMass, StepInput<1>{.amplitude = 0.0}, Estimate<1>{.qdot = Vec<1>(v0)}, options);
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    const long lag = std::max(0L, static_cast<long>(i) - d);
    EXPECT_NEAR(run.samples[i].y[0], v0 * lag * delta, 1e-13) << i;
    EXPECT_EQ(run.samples[i].y[0], run.truth[static_cast<std::size_t>(lag)].q[0]) << i;
  }
}

TEST(SampledRun, JitteredInstantsAreWithinTheirBoundAndTheTruthIsTakenThere) {
  // Jitter J = 0.3: |t'_k − k δ| <= 0.3 δ; the truth (constant velocity 1) is q = t'_k up to the
  // rounding of 800 RK4 additions (1e-13), while the samples keep t_k = k δ. A truth taken at
  // k δ instead would be off by up to 0.3 δ = 3e-4.
  const double delta = 1e-3;
  SamplingOptions options{.delta = delta, .duration = 0.2};
  options.sensor.jitter_fraction = 0.3;
  options.sensor.seed = 99;
  const SampledRun<1> run =
      simulate_sampled(kFreeMass, StepInput<1>{.amplitude = 0.0}, Estimate<1>{.qdot = Vec<1>(1.0)}, options);
  double max_offset = 0.0;
  for (std::size_t i = 0; i < run.samples.size(); ++i) {
    const double offset = run.sample_instants[i] - static_cast<double>(i) * delta;
    EXPECT_LE(std::abs(offset), 0.3 * delta + 1e-18);
    max_offset = std::max(max_offset, std::abs(offset));
    EXPECT_NEAR(run.truth[i].q[0], run.sample_instants[i], 1e-13);
    EXPECT_DOUBLE_EQ(run.samples[i].t, static_cast<double>(i) * delta);
  }
  EXPECT_GT(max_offset, 0.2 * delta);  // the jitter is really there
  EXPECT_EQ(run.sample_instants[0], 0.0);
}

TEST(SampledRun, InputDisturbanceReachesThePlantButNotTheSamples) {
  // A bias b = 0.25 on u = 1: q(t) = (1 + b) t² / 2 exactly; the samples record u = 1.
  SamplingOptions options{.delta = 1e-2, .duration = 1.0};
  options.disturbance.joints = {{.terms = {DisturbanceTerm::constant(0.25)}}};
  const SampledRun<1> run = simulate_sampled(kFreeMass, StepInput<1>{}, Estimate<1>{}, options);
  const double t = run.samples.back().t;
  EXPECT_NEAR(run.truth.back().q[0], 1.25 * t * t / 2, 1e-12);
  EXPECT_EQ(run.samples.back().u[0], 1.0);
}

TEST(SampledRun, DisturbanceTermsAddUpAndEnterAsForceOrAcceleration) {
  // Δ(t) = 0.5 sin 2t + 0.5 cos 2t + 0.2 + 0.3 [t ≥ 0.505] + 0.4 (t − 0.255) [t ≥ 0.255], held at
  // t_k = k δ (t0 between samples, so no tie), on a free mass m = 2: q̈ = a_k = Δ(t_k) / m as a force,
  // Δ(t_k) as an acceleration, over [t_k, t_{k+1}). So v_{k+1} = v_k + δ a_k and
  // q_{k+1} = q_k + δ v_k + δ² a_k / 2 exactly; RK4 is exact on these quadratics, 1e-12 is rounding.
  const double delta = 0.01, mass = 2.0;
  const MassSpring free_mass{.mass = mass};
  auto delta_at = [](double t) {
    return 0.5 * std::sin(2 * t) + 0.5 * std::cos(2 * t) + 0.2 + (t >= 0.505 ? 0.3 : 0.0) +
           (t >= 0.255 ? 0.4 * (t - 0.255) : 0.0);
  };
  for (const bool as_acceleration : {false, true}) {
    SamplingOptions options{.delta = delta, .duration = 1.0};
    options.disturbance.joints = {
        {.terms = {DisturbanceTerm::sinusoid(0.5, 2.0), DisturbanceTerm::sinusoid(0.5, 2.0, std::numbers::pi / 2),
                   DisturbanceTerm::constant(0.2), DisturbanceTerm::step(0.3, 0.505),
                   DisturbanceTerm::ramp(0.4, 0.255)},
         .as_acceleration = as_acceleration}};
    const SampledRun<1> run = simulate_sampled(free_mass, StepInput<1>{.amplitude = 0.0}, Estimate<1>{}, options);
    double q = 0.0, v = 0.0;
    for (std::size_t k = 0; k < run.samples.size(); ++k) {
      ASSERT_NEAR(run.truth[k].q[0], q, 1e-12) << "k = " << k << (as_acceleration ? ", acceleration" : ", force");
      ASSERT_NEAR(run.truth[k].qdot[0], v, 1e-12) << "k = " << k;
      EXPECT_EQ(run.samples[k].u[0], 0.0);  // the samples record the controller's input only
      const double a = delta_at(static_cast<double>(k) * delta) / (as_acceleration ? 1.0 : mass);
      q += delta * v + delta * delta * a / 2;
      v += delta * a;
    }
  }
}

TEST(SampledRun, SameSeedSameNoisySamples) {
  SamplingOptions options{.delta = 1e-3, .duration = 0.1};
  options.sensor.noise = MeasurementNoise::gaussian(1e-3);
  options.sensor.seed = 3;
  const auto a = simulate_sampled(kFreeMass, StepInput<1>{}, Estimate<1>{}, options);
  const auto b = simulate_sampled(kFreeMass, StepInput<1>{}, Estimate<1>{}, options);
  options.sensor.seed = 4;
  const auto c = simulate_sampled(kFreeMass, StepInput<1>{}, Estimate<1>{}, options);
  int differ = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].y[0], b.samples[i].y[0]);
    differ += a.samples[i].y[0] != c.samples[i].y[0];
  }
  EXPECT_GT(differ, 90);
}

TEST(SampledRun, AStopRequestEndsTheRunWithinOneBlockOfSamples) {
  // The controller sets the flag at sample 5000 of 20001; the loop looks at it every
  // StopRequest::kSamplesBetweenChecks = 4096 samples, so it throws at sample 8192, the next
  // look, having called the controller 8192 times: never earlier, never later.
  std::atomic<bool> stop{false};
  long calls = 0;
  const auto controller = [&](double, const Vec<1>&, const Vec<1>&) {
    if (++calls == 5000) stop = true;
    return Vec<1>(0.0);
  };
  const SamplingOptions options{.delta = 1e-4, .duration = 2.0};
  EXPECT_THROW(simulate_sampled(kFreeMass, controller, Estimate<1>{}, options, StopRequest(&stop)), RunStopped);
  EXPECT_EQ(calls, 2 * static_cast<long>(StopRequest::kSamplesBetweenChecks));
  // A flag never set leaves the run whole.
  const std::atomic<bool> never{false};
  EXPECT_EQ(simulate_sampled(kFreeMass, StepInput<1>{.amplitude = 0.0}, Estimate<1>{}, options, StopRequest(&never))
                .samples.size(),
            20001u);
}

TEST(OpenLoopInputs, ChirpFrequencyAndMultisineMatchTheirFormulas) {
  // Chirp: zero crossings of sin(2π φ(t)) at φ = n/2; with f0 = 1, f1 = 3, T = 2,
  // φ(t) = t + t²/2, so φ = 1 at t = √3 − 1. After T the phase runs at f1: φ(3) = 4 + 3 = 7.
  const ChirpInput<1> chirp{.amplitude = 2.0, .start_frequency = 1.0, .end_frequency = 3.0, .sweep_time = 2.0};
  const Vec<1> z = Vec<1>::Zero();
  EXPECT_NEAR(chirp(std::sqrt(3.0) - 1.0, z, z)[0], 0.0, 1e-12);
  EXPECT_NEAR(chirp(3.0, z, z)[0], 0.0, 1e-12);
  EXPECT_NEAR(chirp(3.0 + 1.0 / 12.0, z, z)[0], 2.0, 1e-12);  // a quarter period of 3 Hz later
  const MultisineInput<1> multi{.amplitudes = {1.0, 0.5}, .frequencies = {1.0, 2.0}, .phases = {0.0, 0.0}};
  EXPECT_NEAR(multi(0.125, z, z)[0], std::sin(0.25 * std::numbers::pi) + 0.5, 1e-12);
  EXPECT_THROW((MultisineInput<1>{.amplitudes = {1.0}, .frequencies = {}}.validate()), std::invalid_argument);
  EXPECT_EQ(StepInput<1>{.step_time = 1.0}(0.999, z, z)[0], 0.0);
  EXPECT_EQ(StepInput<1>{.step_time = 1.0}(1.0, z, z)[0], 1.0);
}

}  // namespace
}  // namespace stobench
