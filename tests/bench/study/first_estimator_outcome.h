#pragma once
// The outcome of a one-cell scenario's first estimator: the scenario parsed and its first grid
// point's cell run with the scenario's seed, as `stobench run` would.

#include <nlohmann/json.hpp>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/scenario.h"

namespace stobench::testing {

inline EstimatorOutcome first_estimator_outcome(const nlohmann::json& scenario) {
  const Scenario s = parse_scenario(scenario, "inline");
  return run_cell(parse_case(s.grid[0].scenario, "inline"), 0, 0, s.base_seed).estimators.at(0);
}

}  // namespace stobench::testing
