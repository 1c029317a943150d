#pragma once
// What the scenario reader says of a scenario: its error message, or "accepted". For the tests
// that a bad scenario is refused at its JSON path.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "bench/study/scenario.h"

namespace stobench::testing {

inline std::string scenario_error(const nlohmann::json& scenario) {
  try {
    parse_scenario(scenario, "inline");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

}  // namespace stobench::testing
