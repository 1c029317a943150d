// The friction fit's cost per logged sample (stobench identify without its law comparison):
// the equation error, the shooting fit with its Huber passes, both covariances and f+, on logs of
// the Stribeck joint of `simulate-log stribeck_joint` (1 ms sampling, a Schroeder multisine of
// 1 N m RMS over 0.25 … 1.5 Hz, 1e-4 rad of sensor noise) fitted with its own law. Two lengths, so
// that the report shows the cost growing with the samples (a fixed part would make the shorter
// log's cost per sample the larger).

#include <benchmark/benchmark.h>

#include "identification/friction_identification.h"
#include "identification/log_generator.h"
#include "stobench/plants/friction_joint.h"
#include "stobench/plants/stribeck_friction.h"

namespace stobench {
namespace {

GeneratedLog stribeck_log(double duration) {
  const FrictionJoint<StribeckFriction> joint{
      .inertia = 0.5,
      .gravity = 0.0,
      .offset = 0.0,
      .joint_friction = {.coulomb = 0.25, .static_friction = 0.4, .stribeck_velocity = 0.2, .viscous = 0.2}};
  LogNoise noise;
  noise.position_std = 1e-4;
  noise.seed = 7;
  return generate_log(joint, schroeder_multisine<1>(1.0, 0.25, 6), {.delta = 1e-3, .duration = duration, .truth = {}},
                      noise);
}

/// state.range(0): the log's duration in seconds.
void identify_fit(benchmark::State& state) {
  const GeneratedLog g = stribeck_log(static_cast<double>(state.range(0)));
  IdentificationOptions options;
  options.model = FrictionModel::kStribeck;
  for (auto _ : state) {
    Identification id = identify(g.log, options);
    benchmark::DoNotOptimize(id.joints.data());
  }
  // The report's ns/step column is then ns per logged sample.
  state.counters["n"] = 1;
  state.counters["steps"] = static_cast<double>(g.log.samples());
  state.counters["samples_per_second"] =
      benchmark::Counter(static_cast<double>(g.log.samples()), benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(identify_fit)->Name("Identification/stribeck_fit_seconds")->Arg(10)->Arg(40)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stobench
