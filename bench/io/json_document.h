#pragma once
// The one way stobench reads a JSON document (scenarios, cells, tables, tuned gains,
// identification files, benchmark reports): bounded in size and nesting depth, parsed without
// recursion, and every failure a std::invalid_argument naming the file and the JSON path:
//   d.json: $[0][0]...[0]: nested more than 64 levels deep
//   s.json: $.sampling.delta: the number 1e400 is out of the range of a double
// No library exception reaches the caller, and no value deeper than the limit is ever built, so
// code that walks a document recursively (comparisons, dumps, error snippets) is bounded too.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace stobench {

/// The largest JSON file stobench reads: a table of the largest grid stays far below.
inline constexpr std::size_t kMaxJsonBytes = std::size_t{256} << 20;
/// The deepest nesting of arrays and objects accepted: a table (a scenario inside) needs about 8.
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Parses text (at most kMaxJsonBytes, nested at most kMaxJsonDepth levels; duplicate keys are
/// refused). Errors are JsonInputError with the path "<source_name>: $...".
nlohmann::json parse_json_text(std::string_view text, const std::string& source_name);

/// The JSON document in the file at path (errors as parse_json_text's, and one naming the file
/// if it cannot be opened or is too large).
nlohmann::json read_json_file(const std::string& path);

}  // namespace stobench
