#include "bench/timing/benchmark_inputs.h"

#include <numbers>

#include "stobench/plants/pendulum.h"
#include "stobench/plants/sampled_run.h"
#include "stobench/plants/twisting_controller.h"

namespace stobench {
namespace {

const SampledRun<1>& paper_run() {
  static const SampledRun<1> run = [] {
    SamplingOptions options;  // the paper's δ = 1e-5 s, 1.5 s
    Estimate<1> x0;
    x0.q[0] = std::numbers::pi / 4;
    return simulate_sampled(Pendulum::paper(), TwistingController<1>{}, x0, options);
  }();
  return run;
}

}  // namespace

template <int N>
const StepWindow<N>& paper_step_window() {
  static const StepWindow<N> window = [] {
    static_assert(kStepWindowStart + (N - 1) * kCoordinateShift + kStepWindowLength <= 150001,
                  "the window must fit in the paper's 1.5 s run");
    const SampledRun<1>& run = paper_run();
    StepWindow<N> w;
    w.samples.resize(kStepWindowLength);
    for (int k = 0; k < kStepWindowLength; ++k) {
      w.samples[k].t = run.samples[kStepWindowStart + k].t;
      for (int j = 0; j < N; ++j) {
        const long source = kStepWindowStart + k + static_cast<long>(j) * kCoordinateShift;
        w.samples[k].y[j] = run.samples[source].y[0];
        w.samples[k].u[j] = run.samples[source].u[0];
      }
    }
    for (int j = 0; j < N; ++j) {
      const long source = kStepWindowStart + static_cast<long>(j) * kCoordinateShift;
      w.x0.q[j] = run.truth[source].q[0];
      w.x0.qdot[j] = run.truth[source].qdot[0];
    }
    return w;
  }();
  return window;
}

template const StepWindow<1>& paper_step_window<1>();
template const StepWindow<2>& paper_step_window<2>();
template const StepWindow<6>& paper_step_window<6>();
template const StepWindow<12>& paper_step_window<12>();

}  // namespace stobench
