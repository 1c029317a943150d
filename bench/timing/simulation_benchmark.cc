// The whole simulation, in simulated steps per second: the paper's example (pendulum with Coulomb
// friction, RK4 event-driven truth at 4 substeps per sample, twisting controller fed the true
// state) sampled by plants/sampled_run.h, then each estimator over the samples, as the study
// runner does (bench/study/cell_runner.cc). Its floor is one hand-written loop over the same truth
// simulator, controller and floor step (bench/timing/step_floors.h), storing nothing.

#include <benchmark/benchmark.h>

#include <numbers>
#include <string>
#include <vector>

#include "bench/experiments/paper_example.h"
#include "bench/timing/decoupled_pendulum_model.h"
#include "bench/timing/step_floors.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/sampled_run.h"
#include "stobench/plants/twisting_controller.h"

namespace stobench {
namespace {

/// 0.1 s of the paper's example from t = 0 (the transient included), at δ = 1e-5 s.
constexpr double kSimulatedSeconds = 0.1;

SamplingOptions simulation_sampling() {
  SamplingOptions options;
  options.duration = kSimulatedSeconds;
  return options;
}

Estimate<1> paper_initial_state() {
  Estimate<1> x0;
  x0.q[0] = std::numbers::pi / 4;
  return x0;
}

/// floor: the full name of the row this one is compared with, or empty.
void set_counters(benchmark::State& state, long steps, const std::string& floor) {
  state.counters["n"] = 1;
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsIterationInvariantRate);
  if (!floor.empty()) state.SetLabel("floor=" + floor);
}

/// Truth integration and sampling alone.
void plant_only(benchmark::State& state) {
  const SamplingOptions options = simulation_sampling();
  for (auto _ : state) {
    SampledRun<1> run = simulate_sampled(Pendulum::paper(), TwistingController<1>{}, paper_initial_state(), options);
    benchmark::DoNotOptimize(run.samples.data());
  }
  set_counters(state, options.sample_count(), "");
}

/// One study cell's work for one estimator: sample the plant, then run the estimator over it.
template <Discretization D>
void sto_run(benchmark::State& state) {
  const SamplingOptions options = simulation_sampling();
  PaperExampleConfig config;
  config.discretization = D;
  PaperObserver observer = make_paper_observer(config);
  for (auto _ : state) {
    SampledRun<1> run = simulate_sampled(Pendulum::paper(), TwistingController<1>{}, paper_initial_state(), options);
    std::vector<Estimate<1>> estimates(run.samples.size());
    observer.reset(Estimate<1>{});
    for (std::size_t k = 0; k < run.samples.size(); ++k) estimates[k] = observer.step(run.samples[k]);
    benchmark::DoNotOptimize(estimates.data());
  }
  set_counters(state, options.sample_count(), "Simulation/floor_sto_" + std::string(discretization_name(D)));
}

/// The floor: truth, controller and the floor step in one loop.
template <class Floor>
void floor_run(benchmark::State& state) {
  const SamplingOptions options = simulation_sampling();
  const long count = options.sample_count();
  const TwistingController<1> controller{};
  Floor floor(SuperTwistingFloorGains{}, DecoupledPendulumModel<1>());
  for (auto _ : state) {
    TruthSimulator<Pendulum> truth(Pendulum::paper(), options.truth);
    truth.reset(0.0, paper_initial_state().q, paper_initial_state().qdot);
    floor.reset(Estimate<1>{});
    for (long k = 0; k < count; ++k) {
      const double t = static_cast<double>(k) * options.delta;
      const Vec<1> u = controller(t, truth.q(), truth.qdot());
      floor.step(Sample<1>{t, truth.q(), u});
      benchmark::DoNotOptimize(floor);
      if (k + 1 < count) truth.advance(options.delta, u);
    }
  }
  set_counters(state, count, "");
}

}  // namespace

// The registration names are what the report pairs: "Simulation/<x>" with "Simulation/floor_<x>".
BENCHMARK(plant_only)->Name("Simulation/plant_only")->Unit(benchmark::kMillisecond);
#define STOBENCH_SIMULATION_CASE(disc, Disc, Floor)                                                       \
  BENCHMARK(sto_run<Discretization::Disc>)->Name("Simulation/sto_" #disc)->Unit(benchmark::kMillisecond); \
  BENCHMARK(floor_run<Floor<1>>)->Name("Simulation/floor_sto_" #disc)->Unit(benchmark::kMillisecond)
STOBENCH_SIMULATION_CASE(explicit_euler, kExplicitEuler, SuperTwistingExplicitFloor);
STOBENCH_SIMULATION_CASE(semi_implicit, kSemiImplicit, SuperTwistingSemiImplicitFloor);
STOBENCH_SIMULATION_CASE(implicit, kImplicit, SuperTwistingImplicitFloor);

}  // namespace stobench
