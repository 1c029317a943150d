#pragma once
// A study described in one JSON file (schema: docs/scenario.md, docs/scenario.schema.json).
//
//   {
//     "schema": "stobench/scenario/v1",
//     "name": "paper_example",
//     "plant":       {"type": "pendulum", ...plant parameters...},
//     "initial_state": {"q": [0.785...], "qdot": [0]},
//     "controller":  {"type": "twisting", "feedback": "true_state", ...},
//     "sampling":    {"delta": 1e-5, "duration": 1.5},
//     "measurement": {...noise, quantization, delay...},
//     "seeds":       {"base": 1, "count": 10},
//     "estimators":  [{"name": "super_twisting", "label": "sto", "params": {...}}, ...],
//     "metrics":     {"position_band": 1e-6, "velocity_band": 5e-3},
//     "sweep":       {"sampling.delta": [1e-3, 1e-4], "measurement.noise.sigma": {"from": 0, "to": 1e-3, "count": 5},
//                     "plant.friction.law": ["coulomb_viscous", "stribeck"]}
//   }
//
// The sweep is a grid: the Cartesian product of its entries, in the order of their paths. Each
// grid point is the scenario with the swept values put in place, and is validated before
// anything runs, so a study never stops half-way on a bad value.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stobench {

inline constexpr const char* kScenarioSchema = "stobench/scenario/v1";

/// One point of the sweep grid: the values put in place, and the resulting scenario.
struct GridPoint {
  std::vector<std::pair<std::string, nlohmann::json>> overrides;  ///< (path, number or category), in sweep order
  nlohmann::json scenario;                                        ///< the scenario at this point, without "sweep"
};

/// One cell of a study by its grid point and replicate: "g<G>_r<R>", the name of its cell file.
struct CellId {
  int grid = 0;
  int replicate = 0;
  bool operator==(const CellId&) const = default;
};

/// The cells whose time series a study keeps ("traces": {"cells": [...], "stride": N}; `run --traces`):
/// every stride-th sample's t, the truth and each estimator's estimate (bench/study/study_runner.h).
/// What a study writes, not what it computes: not part of the fingerprint.
struct TraceSelection {
  std::vector<CellId> cells;
  int stride = 1;
  bool contains(CellId c) const;
};

struct Scenario {
  std::string name;
  nlohmann::json source;        ///< the file as given (without the "fingerprint" and "traces" keys)
  std::string fingerprint;      ///< scenario_fingerprint(source): in scenario.json, every cell and the table
  std::vector<GridPoint> grid;  ///< at least one point (no sweep: the scenario itself)
  std::uint64_t base_seed = 1;
  int seed_count = 1;
  std::vector<std::string> estimator_labels;
  TraceSelection traces;
};

/// The hash of a scenario in its canonical form (nlohmann's dump: sorted keys, shortest
/// round-trip numbers), 16 hex digits of FNV-1a 64: what ties a study's cells to the scenario
/// they ran. A document may carry it as "fingerprint" (scenario.json does); it must then match.
std::string scenario_fingerprint(const nlohmann::json& source);

/// Parses and validates; every error is a JsonInputError whose message starts with the JSON path
/// (prefixed by source_name). Each grid point is checked by check_case (see case_runner.h).
Scenario parse_scenario(const nlohmann::json& document, const std::string& source_name);

/// "g<G>_r<R>" as a cell of the study (errors are JsonInputErrors naming where, with the study's range).
CellId parse_cell_id(const std::string& text, const Scenario& scenario, const std::string& where);

/// The "traces" section of a scenario, read at path, of the study's cells (errors name the JSON path).
TraceSelection read_trace_selection(const nlohmann::json& section, const Scenario& scenario, const std::string& path);

/// Reads a file (errors name the file, and the line and column of JSON syntax errors).
Scenario load_scenario(const std::string& path);

/// Every error parse_scenario finds in the document when it reads on past the first (`stobench validate`): the
/// first error of each independent section (the top level, plant, initial_state, controller, sampling,
/// measurement, disturbance, metrics, each estimator, the sweep, seeds, traces), each as
/// "<source_name>: <JSON path>: <what to change>". A section that needs another's values (the metrics' window
/// needs the duration; the controller, the plant) is not checked when that one has an error. Empty when the
/// scenario is valid.
std::vector<std::string> scenario_errors(const nlohmann::json& document, const std::string& source_name);

/// The seed of Monte Carlo replicate r: the same for every grid point and estimator (common random
/// numbers make the comparisons across a sweep sharper). SplitMix64 of base + r.
std::uint64_t replicate_seed(std::uint64_t base, int replicate);

/// "a.b[2].c" -> "/a/b/2/c" (throws JsonInputError for an ill-formed path).
nlohmann::json::json_pointer sweep_path_pointer(const std::string& path, const std::string& where);

}  // namespace stobench
