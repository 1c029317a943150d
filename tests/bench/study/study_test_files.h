#pragma once
// What the study tests compare and where they write: a fresh directory per test, a table's rows,
// a cell's metrics without its timing.

#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "bench/study/cell_files.h"
#include "bench/study/cell_runner.h"
#include "bench/study/result_table.h"

namespace stobench::testing {

/// An empty directory of the temporary folder for this test process, named after `name`.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("stobench_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir;
}

/// The rows of the table at table_path, as text (rows are byte-identical or they differ).
inline std::string rows_of(const std::string& table_path) { return load_table(table_path).at("rows").dump(); }

/// A cell's metrics and parameters, without the measured cost per step (a timing, different on every run).
inline std::string metrics_of(const CellResult& cell) {
  nlohmann::json estimators = to_json(cell).at("estimators");
  for (nlohmann::json& e : estimators) e.erase("ns_per_step");
  return estimators.dump();
}

}  // namespace stobench::testing
