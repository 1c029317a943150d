#pragma once
// The baselines the step-cost benchmarks time, and their floors, built as on the paper's example:
// each estimator with the parameters its tuning rule gives from what the paper's example knows
// (paper_knowledge, estimators/tuning_rules.h), through the same factory a study uses
// (bench/registry/estimator_set.h), on the benchmark model of n uncoupled pendulums. Shared by
// bench/timing/step_cost_baselines_benchmark.cc and tests/bench/timing/step_floors_test.cc, so the test checks
// the floors the benchmarks run.

#include <string_view>
#include <variant>

#include "bench/experiments/paper_example.h"
#include "bench/registry/estimator_set.h"
#include "bench/registry/tuned_params.h"
#include "bench/timing/decoupled_pendulum_model.h"
#include "bench/timing/step_floor_ekf.h"
#include "bench/timing/step_floors.h"
#include "bench/timing/step_floors_linear.h"

namespace stobench {

/// The estimator `name` (of estimator_names()) as its concrete type E, tuned for the paper.
template <class E, NominalModel Model>
E make_paper_tuned(std::string_view name, const Model& model) {
  const PaperExampleConfig config;
  return std::get<E>(make_estimator(name, tuned_params(name, paper_knowledge(config)), model, config.delta,
                                    "step_cost." + std::string(name)));
}

template <int N>
using BenchModel = DecoupledPendulumModel<N>;

template <int N>
LuenbergerObserver<BenchModel<N>> make_bench_luenberger() {
  return make_paper_tuned<LuenbergerObserver<BenchModel<N>>>("luenberger", BenchModel<N>());
}
template <int N>
LuenbergerFloor<N> make_luenberger_floor() {
  const LuenbergerObserver<BenchModel<N>> observer = make_bench_luenberger<N>();
  return LuenbergerFloor<N>(observer.l1(), observer.l2(), PaperExampleConfig{}.delta, BenchModel<N>());
}

template <int N>
HighGainObserver<BenchModel<N>> make_bench_high_gain() {
  return make_paper_tuned<HighGainObserver<BenchModel<N>>>("high_gain", BenchModel<N>());
}
template <int N>
HighGainFloor<N> make_high_gain_floor() {
  const auto g = make_bench_high_gain<N>().gains();
  return HighGainFloor<N>(g.a1, g.a2, g.epsilon, PaperExampleConfig{}.delta, BenchModel<N>());
}

template <int N>
ExtendedKalmanFilter<BenchModel<N>> make_bench_ekf() {
  return make_paper_tuned<ExtendedKalmanFilter<BenchModel<N>>>("ekf", BenchModel<N>());
}
template <int N>
EkfFloor<N> make_ekf_floor() {
  return EkfFloor<N>(make_bench_ekf<N>().parameters(), PaperExampleConfig{}.delta, BenchModel<N>());
}

template <int N, int kOrder>
KalmanFilter<N, kOrder> make_bench_kalman() {
  return make_paper_tuned<KalmanFilter<N, kOrder>>(kOrder == 2 ? "kalman" : "kalman_ca", BenchModel<N>());
}
template <int N, int kOrder>
KalmanFloor<N, kOrder> make_kalman_floor() {
  const KalmanFilter<N, kOrder> filter = make_bench_kalman<N, kOrder>();
  return KalmanFloor<N, kOrder>([&](int j) { return filter.gain(j); }, PaperExampleConfig{}.delta);
}

template <int N>
LevantDifferentiator<N> make_bench_levant() {
  return make_paper_tuned<LevantDifferentiator<N>>("levant", BenchModel<N>());
}
template <int N>
LevantFloor<N> make_levant_floor() {
  const LevantDifferentiator<N> levant = make_bench_levant<N>();
  const auto& sto = levant.super_twisting();
  SuperTwistingFloorGains g;
  g.alpha = sto.gains().alpha[0];
  g.lambda = sto.gains().lambda[0];
  g.delta = sto.delta();
  g.filter_gain = -std::expm1(-g.delta / sto.options().injection_time_constant);
  return LevantFloor<N>(g, BenchModel<N>());
}

/// The paper's observer model (PlantNominalModel<Pendulum>: input, gravity, viscous; the model a
/// study of the paper's example runs), for the n = 1 rows against the same floors.
inline PlantNominalModel<Pendulum> paper_model() {
  return PlantNominalModel<Pendulum>(Pendulum::paper(), NominalTerms{});
}

/// The friction-augmented EKF on the paper's observer model, and its floor (n = 1: the benchmark
/// model's pendulum is the paper model's).
inline ExtendedKalmanFilter<PlantNominalModel<Pendulum>, true> make_paper_ekf_friction() {
  return make_paper_tuned<ExtendedKalmanFilter<PlantNominalModel<Pendulum>, true>>("ekf_friction", paper_model());
}
inline EkfFrictionFloor<1> make_ekf_friction_floor() {
  return EkfFrictionFloor<1>(make_paper_ekf_friction().parameters(), PaperExampleConfig{}.delta, BenchModel<1>());
}

}  // namespace stobench
