// Fuzzes the scenario parser and validator: any bytes either parse to a valid scenario or are
// rejected with std::invalid_argument; nothing else (a crash, another exception, UB) is allowed.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "bench/study/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::json document = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (document.is_discarded()) return 0;
  try {
    const stobench::Scenario s = stobench::parse_scenario(document, "fuzz");
    if (s.grid.empty()) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
