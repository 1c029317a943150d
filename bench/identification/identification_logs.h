#pragma once
// Logs for identification from scenario files, without hardware: `stobench simulate-log SCENARIO`
// runs the scenario's plant (any plant and friction law it can name) under its controller or
// open-loop input, from its initial state, through its "measurement" section (noise,
// quantization, delay, jitter) and its input disturbance, and keeps what a data logger records:
// t_k, y_k and the commanded u_k of every joint (docs/identification.md). The sensor's seed is
// the one `stobench run` gives the scenario's first replicate, so the log is exactly the samples
// that replicate's estimators see.
//
// Two built-in scenarios are named rather than given as files: "pendulum" (the paper's pendulum)
// and "stribeck_joint" (a block with Stribeck friction whose Stribeck velocity the input
// resolves), each driven open loop by the Schroeder multisine of identification/log_generator.h.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "identification/log_generator.h"

namespace stobench {

struct SimulatedLogOptions {
  std::optional<std::uint64_t> seed;  ///< the sensor's seed; default: the scenario's first replicate's
  bool with_velocity = false;         ///< log the true velocity as qdot
  double outlier_fraction = 0.0;      ///< spikes added after the sensor (LogNoise): a sensor glitch
  double outlier_size = 0.0;          ///< [rad]
};

struct SimulatedLog {
  GeneratedLog run;
  nlohmann::json header;  ///< what produced the log: the scenario as run, the seed, the outliers, provenance
};

/// The names of the built-in scenarios.
std::vector<std::string> built_in_log_scenario_names();

/// The built-in scenario of that name, if there is one.
std::optional<nlohmann::json> built_in_log_scenario(const std::string& name);

/// Simulates one case of the scenario document (errors are JsonInputErrors naming source and the
/// JSON path; a sweep, or a controller fed the estimate, is refused: a log is one run of the
/// true closed loop).
SimulatedLog simulate_log(const nlohmann::json& scenario, const std::string& source,
                          const SimulatedLogOptions& options);

/// The log as CSV (identification/log_csv.h), with its header as '#' comment lines the reader skips.
std::string simulated_log_csv(const SimulatedLog& log);

}  // namespace stobench
