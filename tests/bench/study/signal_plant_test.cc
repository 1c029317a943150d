// The signal plant: q(t) given by the disturbance algebra, its derivatives in closed form, the
// truth the signal itself; estimators run on it with a zero model.

#include "stobench/plants/signal_plant.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/scenario.h"
#include "tests/bench/study/scenario_error.h"

namespace stobench {
namespace {

TEST(SignalPlant, VelocityAndAccelerationMatchCentralDifferences) {
  // q = 1 + 0.7 sin(2t + 0.3) + 0.5 (t - 0.2)[t >= 0.2], away from the ramp's kink. A central
  // difference of step h errs by h^2 |f'''| / 6: for q', 1e-8 x 0.7 x 2^3 / 6 = 9.3e-9; for q''
  // (the difference of q'), 1e-8 x 0.7 x 2^4 / 6 = 1.9e-8; rounding adds about 2e-16 x 3 / h = 6e-12.
  const SignalPlant signal{.terms = {DisturbanceTerm::constant(1.0), DisturbanceTerm::sinusoid(0.7, 2.0, 0.3),
                                     DisturbanceTerm::ramp(0.5, 0.2)}};
  const double h = 1e-4;
  for (double t : {0.05, 0.5, 1.3, 2.9}) {
    const auto q = [&](double s) { return signal.derivative(s, 0); };
    const auto qdot = [&](double s) { return signal.derivative(s, 1); };
    EXPECT_NEAR(signal.derivative(t, 1), (q(t + h) - q(t - h)) / (2 * h), 1e-8) << t;
    EXPECT_NEAR(signal.derivative(t, 2), (qdot(t + h) - qdot(t - h)) / (2 * h), 2e-8) << t;
  }
  EXPECT_DOUBLE_EQ(signal.derivative(1.0, 0), 1.0 + 0.7 * std::sin(2.3) + 0.5 * 0.8);
}

TEST(SignalPlant, TheTruthIsTheSignalAtEverySampleInstantEvenWithJitter) {
  const SignalPlant signal{.terms = {DisturbanceTerm::sinusoid(1.0, 3.0)}};
  SamplingOptions sampling;
  sampling.delta = 1e-2;
  sampling.duration = 1.0;
  sampling.sensor.jitter_fraction = 0.3;
  const SampledRun<1> run = simulate_sampled(signal, ZeroInput<1>{}, {Vec<1>(0.0), Vec<1>(3.0)}, sampling);
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    const double t = run.sample_instants[k];
    EXPECT_NEAR(run.truth[k].q[0], std::sin(3 * t), 1e-14) << k;
    EXPECT_NEAR(run.truth[k].qdot[0], 3 * std::cos(3 * t), 1e-14) << k;
  }
}

nlohmann::json levant_on_sine(double delta) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "levant_sine",
    "plant": {"type": "signal", "terms": [{"kind": "sinusoid", "amplitude": 1, "frequency": 1}]},
    "initial_state": {"q": [0], "qdot": [1]},
    "controller": {"type": "none"},
    "sampling": {"delta": 1e-3, "duration": 8},
    "metrics": {"window": [6, 8]},
    "estimators": [{"name": "levant", "params": {"lipschitz_bound": 1}, "initial_estimate": "measured"}]
  })");
  j["sampling"]["delta"] = delta;
  return j;
}

EstimatorOutcome run_one(const nlohmann::json& scenario) {
  const Scenario s = parse_scenario(scenario, "inline");
  return run_cell(parse_case(s.grid[0].scenario, "inline"), 0, 0, s.base_seed).estimators.at(0);
}

TEST(SignalPlant, LevantsDifferentiatorOnASineReachesTheAccuracyOrderOfItsSamplingStep) {
  // After a finite time |q̂ − q| <= γ1 τ² and |q̂̇ − q̇| <= γ2 τ for the sampling step τ: Theorem 2 of
  // Davila, Fridman and Levant (AMCA 2004, the paper this project reproduces) for the sampled
  // super-twisting observer, of which Levant's differentiator is the case of a zero model; γ1, γ2 depend on
  // the gains. With |q̈| <= L and Levant's gains λ = 1.5 √L, α = 1.1 L, scaling the signal by k (and L with
  // it) scales the error equations' solutions by k at the same τ, so the bounds are of the order L τ² and
  // L τ (here q = sin t, L = 1). Levant's own papers (Automatica 34(3), 1998; Int. J. Control 76(9/10), 2003) are
  // the usual citation for these sampled-input orders; their statements could not be checked here, the
  // AMCA paper's Theorem 2 was. From x̂(0) = (y(0), 0) the run starts
  // 1 off in velocity and has converged by t = 6 s; a tenfold smaller step must cut the window's
  // max velocity error by about 10 and the position error by about 100 (accepted: 5..20 and
  // 30..300, the constants of the bounds are not exact at both steps).
  const EstimatorOutcome coarse = run_one(levant_on_sine(1e-3)), fine = run_one(levant_on_sine(1e-4));
  ASSERT_TRUE(coarse.velocity_in_window && fine.velocity_in_window);
  const double velocity_ratio = coarse.velocity_in_window->max / fine.velocity_in_window->max;
  const double position_ratio = coarse.position_in_window->max / fine.position_in_window->max;
  EXPECT_GT(velocity_ratio, 5.0);
  EXPECT_LT(velocity_ratio, 20.0);
  EXPECT_GT(position_ratio, 30.0);
  EXPECT_LT(position_ratio, 300.0);
  // And the errors are of the order L τ and L τ² themselves (within a factor 10 either way).
  EXPECT_LT(fine.velocity_in_window->max, 10 * 1e-4);
  EXPECT_GT(fine.velocity_in_window->max, 0.1 * 1e-4);
  EXPECT_LT(fine.position_in_window->max, 10 * 1e-8);
}

TEST(SignalPlant, AScenarioGivesItsStateAtZeroNoControllerAndNoFrictionOrIsRefused) {
  nlohmann::json off = levant_on_sine(1e-3);
  off["initial_state"]["qdot"] = {0};
  EXPECT_EQ(testing::scenario_error(off),
            "inline: $.initial_state: the signal's state at t = 0 is q = 0, qdot = 1; give initial_state {\"q\": "
            "[0], \"qdot\": [1]}");
  nlohmann::json driven = levant_on_sine(1e-3);
  driven["controller"] = {{"type", "step"}};
  EXPECT_EQ(testing::scenario_error(driven),
            "inline: $.controller.type: a signal plant takes no input; give {\"type\": \"none\"}");
  nlohmann::json step = levant_on_sine(1e-3);
  step["plant"]["terms"].push_back({{"kind", "step"}, {"height", 1}, {"time", 1}});
  EXPECT_EQ(testing::scenario_error(step),
            "inline: $.plant: signal.terms: a step makes q jump (no velocity); use a ramp or a sinusoid");
}

}  // namespace
}  // namespace stobench
