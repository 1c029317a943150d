#pragma once
// The results table of a study: a versioned JSON document (docs/results-table.md) with the
// provenance, the scenario as given, one row per (grid point, estimator) with aggregates over the
// Monte Carlo seeds, and the measured step costs kept apart from the rows (timings are not
// reproducible; rows are, byte for byte).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/study/cell_runner.h"
#include "bench/study/scenario.h"

namespace stobench {

inline constexpr const char* kTableSchema = "stobench/table/v2";

/// The rows of a complete study: cells must hold every (grid point, replicate) once.
nlohmann::json table_rows(const Scenario& scenario, const std::vector<CellResult>& cells);

/// Per (grid point, estimator): the summary of the measured ns per step.
nlohmann::json table_timings(const Scenario& scenario, const std::vector<CellResult>& cells);

/// The whole table document; run_info holds the start and end times, threads and shards.
nlohmann::json build_table(const Scenario& scenario, const std::vector<CellResult>& cells,
                           const nlohmann::json& run_info);

/// Parses and checks a table's text: everything table_markdown reads is there with its type
/// (errors are std::invalid_argument naming source_name and the JSON path).
nlohmann::json parse_table(const std::string& text, const std::string& source_name);

/// Reads and checks a table file.
nlohmann::json load_table(const std::string& path);

/// The table as Markdown: one section per grid point, one line per estimator.
std::string table_markdown(const nlohmann::json& table);

}  // namespace stobench
