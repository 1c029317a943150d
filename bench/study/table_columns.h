#pragma once
// The column model of a rendered results table, shared by its Markdown, CSV and LaTeX renderers:
// which statistics of a row are shown, under which heading and in which unit, and how a grid
// point and a converged fraction read.
//
// Units come from the table's scenario: "units": {"position": "rad"} names the unit of q
// (velocities are in it per second), and a sweep axis may carry "label" and "unit"
// (docs/scenario.md). A scenario without them gives columns without a position unit and grid
// points named by their JSON path.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stobench {

/// What a column measures, which fixes its unit.
enum class Quantity { kTime, kPosition, kVelocity, kRatio, kCount };

/// One metric column: the summary (over seeds) at row[block][metric], or row[metric] if block is empty.
struct TableColumn {
  std::string heading;        ///< in Markdown and CSV: "RMS e2"
  std::string latex_heading;  ///< in LaTeX: "RMS $e_2$"
  std::string key;            ///< in CSV headers: "rms_e2"
  std::string block;          ///< "velocity", "position" or "" (a summary of the row itself)
  std::string metric;         ///< "rms_after_convergence", "chattering", ...
  Quantity quantity;
  const char* format;  ///< printf format of a value in text tables
};

/// The metric columns of TABLE, in order; "rejected" only if some sensor rejected samples, and
/// "implicit fallbacks" only if some implicit super-twisting step found no fixed point.
std::vector<TableColumn> table_columns(const nlohmann::json& table);

/// The summary a column shows of ROW ({"median", "q05", "q95", ...}).
const nlohmann::json& column_summary(const nlohmann::json& row, const TableColumn& column);

/// The scenario's position unit ("rad", "m"), or "" if it gives none.
std::string position_unit(const nlohmann::json& table);

/// The unit of a column: "s", the position unit, it per second, or "" (a ratio, a count, or no unit given).
std::string column_unit(const TableColumn& column, const std::string& position_unit);

/// "NAME [UNIT]", or NAME when there is no unit: a heading of the Markdown and CSV tables.
std::string with_unit(const std::string& name, const std::string& unit);

/// FIELD of SUMMARY printed with FORMAT, or "–" if it is null (no run gave a value).
std::string format_statistic(const nlohmann::json& summary, const char* field, const char* format);

/// One line per row that converged in 0 % of its runs, naming the estimator, the grid point and the
/// velocity band it never entered, and what to change.
std::vector<std::string> convergence_warnings(const nlohmann::json& table);

/// "100 %", "90 % (1 of 10 diverged)" or "diverged".
std::string converged_text(const nlohmann::json& row);

/// One swept parameter of a grid point: its name (the axis label, or its path), unit and value.
struct GridValue {
  std::string name;
  std::string unit;
  nlohmann::json value;  ///< a number, or the category of a categorical axis
};

/// The swept parameters of ROW's grid point, named from TABLE's scenario, in grid order.
std::vector<GridValue> grid_values(const nlohmann::json& table, const nlohmann::json& row);

}  // namespace stobench
