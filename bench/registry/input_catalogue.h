#pragma once
// The sensor imperfections ("measurement") and disturbance terms ("disturbance.terms") a scenario
// can name, each with its keys: the scenario reader takes its kinds from these lists, and
// `stobench list` prints them, as it prints the plants, laws, controllers and estimators.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "stobench/plants/input_disturbance.h"

namespace stobench {

struct InputKind {
  std::string name;               ///< the kind ("gaussian") or the section's key ("delay_samples")
  std::vector<std::string> keys;  ///< the keys it reads, required first
  std::string meaning;
};

/// measurement.noise.kind: none, gaussian, uniform, sinusoidal.
const std::vector<InputKind>& noise_kinds();
/// The other keys of "measurement": quantization, delay_samples, jitter, faults.
const std::vector<InputKind>& sensor_imperfections();
/// disturbance.terms[i].kind: constant, sinusoid, step, ramp.
const std::vector<InputKind>& disturbance_term_kinds();

/// The terms of a disturbance or of a signal plant: an array of {"kind": one of disturbance_term_kinds(),
/// its keys}; errors name each term's JSON path.
std::vector<DisturbanceTerm> read_disturbance_terms(const nlohmann::json& terms, const std::string& path);

/// The names of a list, for the reader's choice (and its "did you mean").
std::vector<std::string> kind_names(const std::vector<InputKind>& kinds);

/// (name, "keys: a, b; meaning") for `stobench list`.
std::vector<std::pair<std::string, std::string>> input_catalogue(const std::vector<InputKind>& kinds);

}  // namespace stobench
