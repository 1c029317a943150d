// The sine and cosine of one argument, portable_sincos (estimators/portable_trig.h) against the C
// library's std::sin and std::cos (which g++ merges into one call of glibc's sincos), over the
// angles the models see: a slow sweep of [−3, 3] rad, consecutive arguments 0.018 rad apart as a
// model's angle moves from step to step, so the C library's branches on the argument's range are
// predicted as they are in a filter.
//   - Trig/*_sincos_latency: a dependent chain, each argument the sweep's next angle plus
//     2^-30 (sin + cos) of the last result, so one call cannot start before the last has ended:
//     what an RK4 stage, which needs the sine of the state its last stage produced, waits for;
//   - Trig/*_sincos_latency_small: the same over [−0.8, 0.8] rad, where glibc takes its shortest
//     path (|x| < 0.855: no reduction, a table and a short polynomial) and ours does all its work
//     (it has no branch): the angles of the step-cost window of the paper's example (about 0.5–0.75 rad);
//   - Trig/*_sincos_throughput: the [−3, 3] sweep's angles independent of each other, sin and cos
//     stored to two arrays, a loop g++ may vectorize for portable_sincos (inlined, branch-free).
// Each row's time is per sincos (the `steps` counter is the sweep's length); `stobench
// bench-report` gives each portable row over the C library's, per repetition.

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <numbers>

#include "stobench/estimators/portable_trig.h"

namespace stobench {
namespace {

constexpr int kSweepLength = 1024;
/// The weight of the last result in the next argument: small enough to keep the argument on the
/// sweep, a data dependency all the same.
constexpr double kFeedback = 0x1p-30;

/// The sweep of [−amplitude, amplitude] rad, amplitude = kCentiradians / 100.
template <int kCentiradians>
const std::array<double, kSweepLength>& sweep() {
  static const std::array<double, kSweepLength> angles = [] {
    std::array<double, kSweepLength> a{};
    for (int i = 0; i < kSweepLength; ++i) {
      a[i] = kCentiradians / 100.0 * std::sin(2 * std::numbers::pi * i / kSweepLength);
    }
    return a;
  }();
  return angles;
}
/// Every one of glibc's argument ranges (|x| < 0.855, < 2.43, and beyond, reduced by multiples of
/// π/2) and every quadrant of ours; and glibc's shortest path only.
constexpr int kModelsRange = 300, kSmallRange = 80;

struct CLibrarySine {
  static SinCos of(double x) { return {std::sin(x), std::cos(x)}; }
};
struct PortableSine {
  [[gnu::always_inline]] static SinCos of(double x) { return portable_sincos(x); }
};

void set_trig_counters(benchmark::State& state) {
  state.counters["n"] = 1;
  state.counters["steps"] = kSweepLength;
}

template <class Of, int kCentiradians>
void sincos_latency(benchmark::State& state) {
  const std::array<double, kSweepLength>& angles = sweep<kCentiradians>();
  double last = 0.0;
  for (auto _ : state) {
    for (const double angle : angles) {
      const SinCos sc = Of::of(angle + kFeedback * last);
      last = sc.sin + sc.cos;
    }
    benchmark::DoNotOptimize(last);
  }
  set_trig_counters(state);
}

template <class Of>
void sincos_throughput(benchmark::State& state) {
  const std::array<double, kSweepLength>& angles = sweep<kModelsRange>();
  std::array<double, kSweepLength> sines, cosines;
  for (auto _ : state) {
    for (int i = 0; i < kSweepLength; ++i) {
      const SinCos sc = Of::of(angles[i]);
      sines[i] = sc.sin;
      cosines[i] = sc.cos;
    }
    benchmark::DoNotOptimize(sines.data());
    benchmark::DoNotOptimize(cosines.data());
    benchmark::ClobberMemory();
  }
  set_trig_counters(state);
}

BENCHMARK_TEMPLATE(sincos_latency, CLibrarySine, kModelsRange)->Name("Trig/glibc_sincos_latency");
BENCHMARK_TEMPLATE(sincos_latency, PortableSine, kModelsRange)->Name("Trig/portable_sincos_latency");
BENCHMARK_TEMPLATE(sincos_latency, CLibrarySine, kSmallRange)->Name("Trig/glibc_sincos_latency_small");
BENCHMARK_TEMPLATE(sincos_latency, PortableSine, kSmallRange)->Name("Trig/portable_sincos_latency_small");
BENCHMARK_TEMPLATE(sincos_throughput, CLibrarySine)->Name("Trig/glibc_sincos_throughput");
BENCHMARK_TEMPLATE(sincos_throughput, PortableSine)->Name("Trig/portable_sincos_throughput");

}  // namespace
}  // namespace stobench
