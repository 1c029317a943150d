// The cost of one super-twisting observer step, against its floor (bench/timing/step_floors.h), for
// n = 1, 2, 6, 12 and each discretization (the fixture: bench/timing/step_cost_fixture.h). The baselines
// are in bench/timing/step_cost_baselines_benchmark.cc.

#include "bench/experiments/paper_example.h"
#include "bench/timing/decoupled_pendulum_model.h"
#include "bench/timing/step_cost_fixture.h"
#include "bench/timing/step_floors.h"
#include "stobench/estimators/super_twisting_observer.h"

namespace stobench {
namespace {

const SuperTwistingFloorGains kFloorGains{};  // const: std::expm1 is not constexpr

/// The paper's gains α = 20, λ = 17, δ = 1e-5 s and τ = 0.01 s, as in the floors.
template <int N, Discretization D>
SuperTwistingObserver<DecoupledPendulumModel<N>> make_sto() {
  using Observer = SuperTwistingObserver<DecoupledPendulumModel<N>>;
  return Observer(DecoupledPendulumModel<N>(),
                  {Vec<N>::Constant(kFloorGains.alpha), Vec<N>::Constant(kFloorGains.lambda)}, kFloorGains.delta,
                  {.discretization = D, .injection_time_constant = 0.01});
}

#define STOBENCH_STO_CASES(N, disc, Disc, Floor)                                             \
  struct StoCase_##disc##_n##N {                                                             \
    static constexpr int kDim = N;                                                           \
    static constexpr const char* kFloor = "floor_sto_" #disc "_n" #N;                        \
    static auto make() { return make_sto<N, Discretization::Disc>(); }                       \
  };                                                                                         \
  struct StoFloorCase_##disc##_n##N {                                                        \
    static constexpr int kDim = N;                                                           \
    static constexpr const char* kFloor = "";                                                \
    static auto make() { return Floor<N>(kFloorGains, DecoupledPendulumModel<N>()); }        \
  };                                                                                         \
  BENCHMARK_TEMPLATE_DEFINE_F(StepCost, sto_##disc##_n##N, StoCase_##disc##_n##N)            \
  (benchmark::State & state) { this->run(state); }                                           \
  BENCHMARK_REGISTER_F(StepCost, sto_##disc##_n##N)->Name("StepCost/sto_" #disc "_n" #N);    \
  BENCHMARK_TEMPLATE_DEFINE_F(StepCost, floor_sto_##disc##_n##N, StoFloorCase_##disc##_n##N) \
  (benchmark::State & state) { this->run(state); }                                           \
  BENCHMARK_REGISTER_F(StepCost, floor_sto_##disc##_n##N)->Name("StepCost/floor_sto_" #disc "_n" #N)

#define STOBENCH_STO_ALL_DISCRETIZATIONS(N)                                            \
  STOBENCH_STO_CASES(N, explicit_euler, kExplicitEuler, SuperTwistingExplicitFloor);   \
  STOBENCH_STO_CASES(N, semi_implicit, kSemiImplicit, SuperTwistingSemiImplicitFloor); \
  STOBENCH_STO_CASES(N, implicit, kImplicit, SuperTwistingImplicitFloor)

STOBENCH_STO_ALL_DISCRETIZATIONS(1);
STOBENCH_STO_ALL_DISCRETIZATIONS(2);
STOBENCH_STO_ALL_DISCRETIZATIONS(6);
STOBENCH_STO_ALL_DISCRETIZATIONS(12);

/// The observer users run on the paper's example: the pendulum plant's nominal model
/// (PlantNominalModel<Pendulum>), built by make_paper_observer.
#define STOBENCH_STO_PAPER_CASE(disc, Disc)                                         \
  struct StoPaperCase_##disc {                                                      \
    static constexpr int kDim = 1;                                                  \
    static constexpr const char* kFloor = "floor_sto_" #disc "_n1";                 \
    static auto make() {                                                            \
      PaperExampleConfig config;                                                    \
      config.discretization = Discretization::Disc;                                 \
      return make_paper_observer(config);                                           \
    }                                                                               \
  };                                                                                \
  BENCHMARK_TEMPLATE_DEFINE_F(StepCost, sto_paper_##disc##_n1, StoPaperCase_##disc) \
  (benchmark::State & state) { this->run(state); }                                  \
  BENCHMARK_REGISTER_F(StepCost, sto_paper_##disc##_n1)->Name("StepCost/sto_paper_" #disc "_n1")

STOBENCH_STO_PAPER_CASE(explicit_euler, kExplicitEuler);
STOBENCH_STO_PAPER_CASE(semi_implicit, kSemiImplicit);
STOBENCH_STO_PAPER_CASE(implicit, kImplicit);

}  // namespace
}  // namespace stobench
