// The cost of one cell of the Monte Carlo study bench/scenarios/monte_carlo_throughput.json (the
// paper's example with every estimator the runner offers) as the study runner runs it
// (bench/study/cell_runner.h, one worker's buffers kept from cell to cell): the truth simulated
// (no truth cache, so each cell pays for its own), the sensor applied, the estimators run, their
// metrics computed; in ns per sample. Its floor is what that work cannot cost less than: the sum
// of each estimator's step cost (its StepCost row on the paper's model) and the truth's simulation
// per sample (Simulation/plant_only), so the ratio measures everything a cell adds to them.
// The study itself shares the truth among a grid point's replicates and steps up to
// kReplicateLanes of them together (bench/study/cell_runner.h, run_replicates): the
// Study/monte_carlo_replicates_* rows time that, against the same cells run one by one.

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/cell_workspace.h"
#include "bench/study/scenario.h"

namespace stobench {
namespace {

/// The StepCost row (bench/timing/step_cost_benchmark.cc, step_cost_baselines_benchmark.cc) that
/// times the estimator of a scenario entry on the paper's model.
std::string step_cost_row(const EstimatorSpec& e) {
  if (e.name == "super_twisting") {
    return "StepCost/sto_paper_" + e.params.value("discretization", std::string("explicit_euler")) + "_n1";
  }
  if (e.name == "kalman" || e.name == "kalman_ca" || e.name == "levant")
    return "StepCost/" + e.name + "_n1";  // no model
  return "StepCost/" + e.name + "_paper_n1";
}

void monte_carlo_cell(benchmark::State& state) {
  const Scenario scenario = load_scenario(STOBENCH_SCENARIOS_DIR "/monte_carlo_throughput.json");
  const CaseSpec spec = parse_case(scenario.grid.front().scenario, scenario.name + ": $");
  CellWorkspace workspace;
  int replicate = 0;
  for (auto _ : state) {
    CellResult cell = run_cell(spec, 0, replicate, replicate_seed(scenario.base_seed, replicate), nullptr, &workspace);
    benchmark::DoNotOptimize(cell.estimators.data());
    ++replicate;
  }
  std::string floor = "floor=";
  for (const EstimatorSpec& e : spec.estimators) floor += step_cost_row(e) + "+";
  floor += "Simulation/plant_only";
  state.SetLabel(floor);
  state.counters["n"] = 1;
  state.counters["steps"] = static_cast<double>(spec.sampling.sample_count());
}

/// The study's cells as its runner runs them, the truth shared by the replicates (TruthCache,
/// simulated before the timing): kReplicateLanes replicates stepped together (run_replicates) per
/// iteration, against the same replicates one at a time (run_cell); ns per sample of a replicate.
void monte_carlo_replicates(benchmark::State& state, bool together) {
  const Scenario scenario = load_scenario(STOBENCH_SCENARIOS_DIR "/monte_carlo_throughput.json");
  const CaseSpec spec = parse_case(scenario.grid.front().scenario, scenario.name + ": $");
  TruthCache truth_cache(1);
  CellWorkspace workspace;
  run_cell(spec, 0, 0, replicate_seed(scenario.base_seed, 0), &truth_cache, &workspace);
  int next = 0;
  for (auto _ : state) {
    std::vector<ReplicateSeed> replicates;
    for (int r = 0; r < kReplicateLanes; ++r, ++next)
      replicates.push_back({next, replicate_seed(scenario.base_seed, next)});
    if (together) {
      std::vector<CellResult> cells = run_replicates(spec, 0, replicates, &truth_cache, &workspace);
      benchmark::DoNotOptimize(cells.data());
    } else {
      for (const ReplicateSeed& r : replicates) {
        CellResult cell = run_cell(spec, 0, r.replicate, r.seed, &truth_cache, &workspace);
        benchmark::DoNotOptimize(cell.estimators.data());
      }
    }
  }
  state.counters["n"] = 1;
  state.counters["steps"] = static_cast<double>(kReplicateLanes) * static_cast<double>(spec.sampling.sample_count());
}

}  // namespace

BENCHMARK(monte_carlo_cell)->Name("Study/monte_carlo_cell")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(monte_carlo_replicates, together, true)
    ->Name("Study/monte_carlo_replicates_together")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(monte_carlo_replicates, one_by_one, false)
    ->Name("Study/monte_carlo_replicates_one_by_one")
    ->Unit(benchmark::kMillisecond);

}  // namespace stobench
