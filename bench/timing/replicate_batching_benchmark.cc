// Batching Monte Carlo replicates: K replicates of one grid point share the truth and the input
// and differ by their measurement noise, so their estimators can step together, K lanes of one
// structure-of-arrays step, instead of one replicate after another as the study runs them. For
// the two floors a study's time depends on most (docs/benchmarks.md):
//   - ReplicateBatching/ekf_batched_K<K>: the EKF floor at n = K (bench/timing/step_floor_ekf.h,
//     one array per state and covariance entry), each coordinate a replicate, against
//     ekf_separate_K<K>, K runs of the EKF floor at n = 1 as the step-cost rows run it;
//   - ReplicateBatching/sto_batched_K<K>: the explicit super-twisting floor at n = K
//     (bench/timing/step_floors.h: its loop over coordinates is already one array per state),
//     each coordinate a replicate, against sto_separate_K<K>, K runs of that floor at n = 1.
// Every row runs K replicates over the StepWindow of the paper's example (bench/timing/benchmark_inputs.h)
// from a reset, replicate r measured through the study's sensor (plants/sensor.h) with Gaussian
// noise and seed r + 1; its time is per replicate-step (the `steps` counter is K times the
// window). `stobench bench-report` gives batched / separate per repetition (no target).
// Under the portable flags g++ (-fopt-info-vec) vectorizes both loops of EkfFloor<K> with
// 16-byte vectors (two replicates per SSE2 register); the super-twisting floor's loop over the
// coordinates it does not (the injection's sign, bench/timing/step_floors.h), so sto_batched
// measures the array layout without SIMD.

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "bench/timing/benchmark_inputs.h"
#include "bench/timing/step_cost_estimators.h"
#include "bench/timing/step_floors.h"
#include "stobench/plants/sensor.h"

namespace stobench {
namespace {

/// The replicates' measurement noise σ [rad] (the cost of a step does not depend on it).
constexpr double kReplicateNoiseSigma = 1e-4;

/// The paper's window as K replicates: batched[k] holds every replicate's sample k (y[r] and
/// u[r] replicate r's), separate[r] replicate r's samples alone; x0 is the window's x0 for each.
template <int K>
struct ReplicateWindow {
  std::vector<Sample<K>> batched;
  std::array<std::vector<Sample<1>>, K> separate;
  Estimate<K> x0;
};

template <int K>
const ReplicateWindow<K>& replicate_window() {
  static const ReplicateWindow<K> window = [] {
    const StepWindow<1>& paper = paper_step_window<1>();
    const std::size_t n = paper.samples.size();
    ReplicateWindow<K> w;
    w.batched.resize(n);
    for (int r = 0; r < K; ++r) {
      SensorOptions options;
      options.noise = MeasurementNoise::gaussian(kReplicateNoiseSigma);
      options.seed = static_cast<std::uint64_t>(r) + 1;
      Sensor<1> sensor(options);
      w.separate[r].resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        const Sample<1>& s = paper.samples[k];
        w.separate[r][k] = {s.t, sensor.measure(s.t, s.y), s.u};
        w.batched[k].t = s.t;
        w.batched[k].y[r] = w.separate[r][k].y[0];
        w.batched[k].u[r] = s.u[0];
      }
      w.x0.q[r] = paper.x0.q[0];
      w.x0.qdot[r] = paper.x0.qdot[0];
    }
    return w;
  }();
  return window;
}

void set_counters(benchmark::State& state, int replicates, std::size_t window) {
  const double steps = static_cast<double>(replicates) * static_cast<double>(window);
  state.counters["n"] = replicates;
  state.counters["steps"] = steps;
  state.counters["steps_per_second"] = benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
}

/// K replicates in one stepper of K lanes.
template <int K, class Batch>
void run_batched(benchmark::State& state, Batch batch) {
  const ReplicateWindow<K>& w = replicate_window<K>();
  for (auto _ : state) {
    batch.reset(w.x0);
    for (const Sample<K>& s : w.batched) {
      batch.step(s);
      benchmark::DoNotOptimize(batch);
    }
  }
  set_counters(state, K, w.batched.size());
}

/// K replicates one after another, each from a reset, as the study runs them.
template <int K, class Scalar>
void run_separate(benchmark::State& state, Scalar scalar) {
  const ReplicateWindow<K>& w = replicate_window<K>();
  const Estimate<1> x0 = paper_step_window<1>().x0;
  for (auto _ : state) {
    for (int r = 0; r < K; ++r) {
      scalar.reset(x0);
      for (const Sample<1>& s : w.separate[r]) {
        scalar.step(s);
        benchmark::DoNotOptimize(scalar);
      }
    }
  }
  set_counters(state, K, w.batched.size());
}

template <int K>
void ekf_batched(benchmark::State& state) {
  run_batched<K>(state, make_ekf_floor<K>());
}
template <int K>
void ekf_separate(benchmark::State& state) {
  run_separate<K>(state, make_ekf_floor<1>());
}
template <int K>
void sto_batched(benchmark::State& state) {
  run_batched<K>(state, SuperTwistingExplicitFloor<K>(SuperTwistingFloorGains{}, DecoupledPendulumModel<K>()));
}
template <int K>
void sto_separate(benchmark::State& state) {
  run_separate<K>(state, SuperTwistingExplicitFloor<1>(SuperTwistingFloorGains{}, DecoupledPendulumModel<1>()));
}

#define STOBENCH_REPLICATE_BATCHING(K)                                              \
  BENCHMARK_TEMPLATE(ekf_batched, K)->Name("ReplicateBatching/ekf_batched_K" #K);   \
  BENCHMARK_TEMPLATE(ekf_separate, K)->Name("ReplicateBatching/ekf_separate_K" #K); \
  BENCHMARK_TEMPLATE(sto_batched, K)->Name("ReplicateBatching/sto_batched_K" #K);   \
  BENCHMARK_TEMPLATE(sto_separate, K)->Name("ReplicateBatching/sto_separate_K" #K)

STOBENCH_REPLICATE_BATCHING(2);
STOBENCH_REPLICATE_BATCHING(4);
STOBENCH_REPLICATE_BATCHING(8);

}  // namespace
}  // namespace stobench
