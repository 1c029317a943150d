// Fuzzes the scenario reader (bench/io/json_document.h) and validator: any bytes either parse to a valid scenario or
// are rejected with std::invalid_argument; nothing else (a crash, another exception, UB) is allowed. The listing of
// every error (scenario_errors, `stobench validate`) reads on past the first error with what the sections before it
// left: it must never throw, be empty exactly when the scenario is valid, and start with the error `run` reports.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bench/io/json_document.h"
#include "bench/study/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  nlohmann::json document;
  try {
    document = stobench::parse_json_text(text, "fuzz");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  const std::vector<std::string> errors = stobench::scenario_errors(document, "fuzz");
  try {
    const stobench::Scenario s = stobench::parse_scenario(document, "fuzz");
    if (s.grid.empty() || !errors.empty()) __builtin_trap();
  } catch (const std::invalid_argument& e) {
    if (errors.empty() || errors.front() != e.what()) __builtin_trap();
  }
  return 0;
}
