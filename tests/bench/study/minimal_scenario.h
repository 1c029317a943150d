#pragma once
// The smallest valid scenario of the scenario tests: the paper's pendulum under the twisting
// controller, one super-twisting observer, 0.1 s at δ = 1e-4 s. A test changes what it checks.

#include <nlohmann/json.hpp>

namespace stobench::testing {

inline nlohmann::json minimal_scenario() {
  return nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "minimal",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.5], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-4, "duration": 0.1},
    "estimators": [{"name": "super_twisting", "params": {"alpha": 20, "lambda": 17}}]
  })");
}

}  // namespace stobench::testing
