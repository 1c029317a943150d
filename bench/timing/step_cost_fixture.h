#pragma once
// The step-cost fixture shared by the step-cost benchmark files: one benchmark iteration runs a
// stepper over the whole StepWindow (bench/timing/benchmark_inputs.h) from a reset; the counters give
// the steps per iteration, so `stobench bench-report` turns the time into ns per step, and the
// label names the floor a row is compared with.

#include <benchmark/benchmark.h>

#include <optional>
#include <string>

#include "bench/timing/benchmark_inputs.h"

namespace stobench {

/// A Case names a stepper type (an Estimator or a floor: reset(x0), step(sample)), how to build
/// it, and the floor it is compared with (empty for a floor).
template <class Case>
class StepCost : public benchmark::Fixture {
 public:
  static constexpr int kDim = Case::kDim;

  void SetUp(const benchmark::State&) override {
    window_ = &paper_step_window<kDim>();
    stepper_.emplace(Case::make());
  }
  void TearDown(const benchmark::State&) override { stepper_.reset(); }

  void run(benchmark::State& state) {
    auto& stepper = *stepper_;
    for (auto _ : state) {
      stepper.reset(window_->x0);
      for (const Sample<kDim>& s : window_->samples) {
        stepper.step(s);
        benchmark::DoNotOptimize(stepper);
      }
    }
    const double steps = static_cast<double>(window_->samples.size());
    state.counters["n"] = kDim;
    state.counters["steps"] = steps;
    state.counters["steps_per_second"] = benchmark::Counter(steps, benchmark::Counter::kIsIterationInvariantRate);
    if (*Case::kFloor) {
      // Appended, not operator+ on a temporary: g++ 12 warns falsely (-Warray-bounds) on that.
      std::string label = "floor=StepCost/";
      label += Case::kFloor;
      state.SetLabel(label);
    }
  }

 private:
  const StepWindow<kDim>* window_ = nullptr;
  std::optional<decltype(Case::make())> stepper_;
};

/// Registers StepCost/<name> for Case (a struct with kDim, kFloor and make()).
#define STOBENCH_STEP_COST(name, Case)                                                              \
  BENCHMARK_TEMPLATE_DEFINE_F(StepCost, name, Case)(benchmark::State & state) { this->run(state); } \
  BENCHMARK_REGISTER_F(StepCost, name)->Name("StepCost/" #name)

}  // namespace stobench
