// Fuzzes the cell reader and the merge path (bench/study/cell_files.h): any bytes are read as the
// cell file g0_r0.json of a fixed one-cell study (the seed corpus holds that study's real cell),
// checked against its scenario, joined with a second shard's copies of it and tabulated, or
// rejected with std::invalid_argument; nothing else (a crash, another exception, UB) is allowed.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "bench/io/json_document.h"
#include "bench/study/cell_files.h"
#include "bench/study/result_table.h"
#include "bench/study/scenario.h"

namespace {

/// The study of tests/fuzz/corpus/cell/ (its cells were written by `stobench run` on it).
constexpr std::string_view kScenario = R"({
  "schema": "stobench/scenario/v1",
  "name": "fuzz_cell",
  "plant": {"type": "pendulum"},
  "initial_state": {"q": [0.7853981633974483], "qdot": [0.0]},
  "controller": {"type": "twisting"},
  "sampling": {"delta": 1e-3, "duration": 0.05},
  "seeds": {"base": 5, "count": 1},
  "estimators": [{"name": "super_twisting", "label": "a", "params": {"alpha": 20, "lambda": 17}},
                 {"name": "luenberger", "label": "b", "params": {"rule": "default", "f_plus": 17, "acceleration_bound": 80}}]
})";

const stobench::Scenario& study() {
  static const stobench::Scenario s =
      stobench::parse_scenario(stobench::parse_json_text(kScenario, "scenario"), "scenario");
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const stobench::Scenario& s = study();
  const std::string path = "a/cells/g0_r0.json";
  try {
    const stobench::CellResult cell = stobench::parse_cell(stobench::parse_json_text(text, path), s, path);
    // An equal copy from another shard is the same cell.
    const std::vector<stobench::CellResult> cells = stobench::join_cells({{path, cell}, {"b/cells/g0_r0.json", cell}});
    if (cells.size() != 1) __builtin_trap();
    if (stobench::table_rows(s, cells).size() != s.estimator_labels.size()) __builtin_trap();
    stobench::table_timings(s, cells);
    // A copy that differs in a metric refuses the merge (or, where adding 1 changes nothing, joins).
    stobench::CellResult other = cell;
    other.estimators.front().position.peak += 1.0;
    stobench::join_cells({{path, cell}, {"b/cells/g0_r0.json", other}});
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
