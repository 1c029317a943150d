// Fuzzes the CSV log reader of `stobench identify`: any bytes either parse to a log whose columns
// all have one value per time, or are rejected with std::invalid_argument (LogFormatError).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "identification/log_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const stobench::MotionLog log = stobench::parse_log_csv(text, "fuzz");
    for (const auto& column : log.q) {
      if (column.size() != log.t.size()) __builtin_trap();
    }
    for (const auto& column : log.u) {
      if (column.size() != log.t.size()) __builtin_trap();
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
