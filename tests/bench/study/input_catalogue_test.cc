// The lists `stobench list` prints of the sensor imperfections and disturbance terms hold what the
// scenario reader reads: every listed key is read (a wrong value is refused at its path, not as an
// unknown key), a term or noise with every listed key is complete, and the command prints them all.

#include "bench/registry/input_catalogue.h"

#include <gtest/gtest.h>

#include "tests/bench/study/scenario_error.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

nlohmann::json pendulum() {
  return nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "catalogue",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.5], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-3, "duration": 0.01},
    "estimators": [{"name": "super_twisting", "params": {"alpha": 20, "lambda": 17}}]
  })");
}

/// {"kind": kind.name, every listed key: 0.25}.
nlohmann::json with_every_key(const InputKind& kind) {
  nlohmann::json j = {{"kind", kind.name}};
  for (const std::string& key : kind.keys) j[key] = 0.25;
  return j;
}

/// The scenario's error when the object at pointer has key set to a string.
std::string error_with_string(nlohmann::json scenario, const std::string& pointer, const std::string& key) {
  scenario[nlohmann::json::json_pointer(pointer)][key] = "x";
  return testing::scenario_error(scenario);
}

TEST(InputCatalogue, EveryDisturbanceTermKindReadsItsListedKeys) {
  for (const InputKind& kind : disturbance_term_kinds()) {
    nlohmann::json j = pendulum();
    j["disturbance"] = {{"terms", {with_every_key(kind)}}};
    EXPECT_EQ(testing::scenario_error(j), "accepted") << kind.name;
    for (const std::string& key : kind.keys) {
      const std::string error = error_with_string(j, "/disturbance/terms/0", key);
      EXPECT_EQ(error.rfind("inline: $.disturbance.terms[0]." + key + ": expected a number", 0), 0u) << error;
    }
  }
}

TEST(InputCatalogue, EveryNoiseKindReadsItsListedKeys) {
  for (const InputKind& kind : noise_kinds()) {
    nlohmann::json j = pendulum();
    j["measurement"] = {{"noise", with_every_key(kind)}};
    EXPECT_EQ(testing::scenario_error(j), "accepted") << kind.name;
    for (const std::string& key : kind.keys) {
      const std::string error = error_with_string(j, "/measurement/noise", key);
      EXPECT_EQ(error.rfind("inline: $.measurement.noise." + key + ": expected a number", 0), 0u) << error;
    }
  }
}

TEST(InputCatalogue, EverySensorImperfectionIsAKeyOfTheMeasurement) {
  for (const InputKind& imperfection : sensor_imperfections()) {
    nlohmann::json j = pendulum();
    j["measurement"] = {{imperfection.name, "x"}};
    const std::string refused = testing::scenario_error(j);
    EXPECT_EQ(refused.rfind("inline: $.measurement." + imperfection.name + ": expected", 0), 0u) << refused;
  }
}

TEST(InputCatalogue, ListPrintsEveryImperfectionAndTermWithItsKeys) {
  const testing::CommandResult r = testing::run_command(std::string(STOBENCH_BINARY) + " list");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const auto* kinds : {&noise_kinds(), &sensor_imperfections(), &disturbance_term_kinds()}) {
    for (const auto& [name, line] : input_catalogue(*kinds)) {
      EXPECT_NE(r.output.find(name), std::string::npos) << name;
      EXPECT_NE(r.output.find(line), std::string::npos) << line;
    }
  }
  for (const char* word : {"gaussian", "quantization", "delay_samples", "jitter", "sinusoid", "ramp", "phase"}) {
    EXPECT_NE(r.output.find(word), std::string::npos) << word;
  }
}

}  // namespace
}  // namespace stobench
