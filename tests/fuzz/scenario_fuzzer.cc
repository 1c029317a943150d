// Fuzzes the scenario reader (bench/io/json_document.h) and validator: any bytes either parse to a valid scenario or
// are rejected with std::invalid_argument; nothing else (a crash, another exception, UB) is allowed.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "bench/io/json_document.h"
#include "bench/study/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const stobench::Scenario s = stobench::parse_scenario(stobench::parse_json_text(text, "fuzz"), "fuzz");
    if (s.grid.empty()) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
