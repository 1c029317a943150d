// Fuzzes the results-table reader used by `stobench report` and `merge`: a table is either read
// and rendered, or rejected with std::invalid_argument.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "bench/study/result_table.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json table = stobench::parse_table(text, "fuzz");
    const std::string markdown = stobench::table_markdown(table);
    if (markdown.empty()) __builtin_trap();
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
