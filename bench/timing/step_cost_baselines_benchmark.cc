// The cost of one step of every baseline (Luenberger, high-gain, EKF, steady-state Kalman CV and
// CA, Levant), against its floor (bench/timing/step_floors_linear.h, bench/timing/step_floor_ekf.h,
// bench/timing/step_floors.h), for n = 1, 2, 6, 12, each tuned by its rule for the paper's example
// (bench/timing/step_cost_estimators.h). The *_paper_n1 rows run the model-based baselines on the
// paper's observer model (PlantNominalModel<Pendulum>), the model a study of the example runs,
// against the same n = 1 floors; ekf_friction_paper_n1, the friction-augmented EKF on that model,
// against its own (floor_ekf_friction_n1, bench/timing/step_floor_ekf.h).

#include "bench/timing/step_cost_estimators.h"
#include "bench/timing/step_cost_fixture.h"

namespace stobench {
namespace {

#define STOBENCH_BASELINE_CASES(N, name, make_estimator_call, make_floor_call) \
  struct name##_n##N {                                                         \
    static constexpr int kDim = N;                                             \
    static constexpr const char* kFloor = "floor_" #name "_n" #N;              \
    static auto make() { return make_estimator_call; }                         \
  };                                                                           \
  struct floor_##name##_n##N {                                                 \
    static constexpr int kDim = N;                                             \
    static constexpr const char* kFloor = "";                                  \
    static auto make() { return make_floor_call; }                             \
  };                                                                           \
  STOBENCH_STEP_COST(name##_n##N, name##_n##N);                                \
  STOBENCH_STEP_COST(floor_##name##_n##N, floor_##name##_n##N)

#define STOBENCH_ALL_BASELINES(N)                                                                  \
  STOBENCH_BASELINE_CASES(N, luenberger, make_bench_luenberger<N>(), make_luenberger_floor<N>());  \
  STOBENCH_BASELINE_CASES(N, high_gain, make_bench_high_gain<N>(), make_high_gain_floor<N>());     \
  STOBENCH_BASELINE_CASES(N, ekf, make_bench_ekf<N>(), make_ekf_floor<N>());                       \
  STOBENCH_BASELINE_CASES(N, kalman, (make_bench_kalman<N, 2>()), (make_kalman_floor<N, 2>()));    \
  STOBENCH_BASELINE_CASES(N, kalman_ca, (make_bench_kalman<N, 3>()), (make_kalman_floor<N, 3>())); \
  STOBENCH_BASELINE_CASES(N, levant, make_bench_levant<N>(), make_levant_floor<N>())

STOBENCH_ALL_BASELINES(1);
STOBENCH_ALL_BASELINES(2);
STOBENCH_ALL_BASELINES(6);
STOBENCH_ALL_BASELINES(12);

/// The model-based baselines on the paper's observer model, against the n = 1 floors.
#define STOBENCH_PAPER_BASELINE(name, E)                                                                  \
  struct name##_paper_n1 {                                                                                \
    static constexpr int kDim = 1;                                                                        \
    static constexpr const char* kFloor = "floor_" #name "_n1";                                           \
    static auto make() { return make_paper_tuned<E<PlantNominalModel<Pendulum>>>(#name, paper_model()); } \
  };                                                                                                      \
  STOBENCH_STEP_COST(name##_paper_n1, name##_paper_n1)

template <NominalModel Model>
using Ekf = ExtendedKalmanFilter<Model, false>;

STOBENCH_PAPER_BASELINE(luenberger, LuenbergerObserver);
STOBENCH_PAPER_BASELINE(high_gain, HighGainObserver);
STOBENCH_PAPER_BASELINE(ekf, Ekf);

struct ekf_friction_paper_n1 {
  static constexpr int kDim = 1;
  static constexpr const char* kFloor = "floor_ekf_friction_n1";
  static auto make() { return make_paper_ekf_friction(); }
};
struct floor_ekf_friction_n1 {
  static constexpr int kDim = 1;
  static constexpr const char* kFloor = "";
  static auto make() { return make_ekf_friction_floor(); }
};
STOBENCH_STEP_COST(ekf_friction_paper_n1, ekf_friction_paper_n1);
STOBENCH_STEP_COST(floor_ekf_friction_n1, floor_ekf_friction_n1);

}  // namespace
}  // namespace stobench
