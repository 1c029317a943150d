#include "bench/study/table_columns.h"

#include <cstdio>

#include "bench/io/json_reader.h"

namespace stobench {
namespace {

/// A string the scenario of TABLE may carry at KEYS (each an object key), or "" if it is absent;
/// a value that is not a string is an error naming its path.
std::string scenario_string(const nlohmann::json& table, const std::vector<std::string>& keys) {
  if (!table.contains("scenario")) return "";
  const nlohmann::json* at = &table["scenario"];
  std::string path = "$.scenario";
  for (const std::string& key : keys) {
    if (!at->is_object() || !at->contains(key)) return "";
    at = &(*at)[key];
    if (key.find('.') == std::string::npos) {
      path += "." + key;
    } else {
      path += "[\"" + key + "\"]";  // a sweep path, as scenario errors name it
    }
  }
  if (!at->is_string()) throw JsonInputError(path, "expected a string, got " + json_snippet(*at));
  return at->get<std::string>();
}

}  // namespace

std::vector<TableColumn> table_columns(const nlohmann::json& table) {
  std::vector<TableColumn> columns = {
      {"t_conv", "$t_\\mathrm{conv}$", "t_conv", "velocity", "convergence_time", Quantity::kTime, "%.4g"},
      {"peak e2", "peak $e_2$", "peak_e2", "velocity", "peak", Quantity::kVelocity, "%.3g"},
      {"RMS e2", "RMS $e_2$", "rms_e2", "velocity", "rms_after_convergence", Quantity::kVelocity, "%.3g"},
      {"max e2", "max $e_2$", "max_e2", "velocity", "max_after_convergence", Quantity::kVelocity, "%.3g"},
      {"peak e1", "peak $e_1$", "peak_e1", "position", "peak", Quantity::kPosition, "%.3g"},
      {"RMS e1", "RMS $e_1$", "rms_e1", "position", "rms_after_convergence", Quantity::kPosition, "%.3g"},
      {"max e1", "max $e_1$", "max_e1", "position", "max_after_convergence", Quantity::kPosition, "%.3g"},
      {"chattering", "chattering", "chattering", "", "chattering", Quantity::kRatio, "%.3g"}};
  // The window's columns appear only in studies with a metrics.window.
  if (!table.at("rows").empty() && table.at("rows")[0].at("velocity").contains("rms_in_window")) {
    columns.insert(
        columns.end() - 1,
        {{"RMS e2 win", "RMS $e_2$ win", "rms_e2_window", "velocity", "rms_in_window", Quantity::kVelocity, "%.3g"},
         {"max e2 win", "max $e_2$ win", "max_e2_window", "velocity", "max_in_window", Quantity::kVelocity, "%.3g"},
         {"RMS e1 win", "RMS $e_1$ win", "rms_e1_window", "position", "rms_in_window", Quantity::kPosition, "%.3g"},
         {"max e1 win", "max $e_1$ win", "max_e1_window", "position", "max_in_window", Quantity::kPosition, "%.3g"}});
  }
  // The column of rejected samples appears only in studies whose sensor had faults.
  for (const nlohmann::json& row : table.at("rows")) {
    const nlohmann::json& mean = row.at("rejected_measurements").at("mean");
    if (!mean.is_null() && mean.get<double>() > 0.0) {
      columns.push_back({"rejected", "rejected", "rejected", "", "rejected_measurements", Quantity::kCount, "%.0f"});
      break;
    }
  }
  // And that of implicit steps taken semi-implicitly only in a study where some were.
  for (const nlohmann::json& row : table.at("rows")) {
    if (row.contains("implicit_fallbacks")) {
      columns.push_back({"implicit fallbacks", "implicit fallbacks", "implicit_fallbacks", "", "implicit_fallbacks",
                         Quantity::kCount, "%.0f"});
      break;
    }
  }
  return columns;
}

const nlohmann::json& column_summary(const nlohmann::json& row, const TableColumn& column) {
  return column.block.empty() ? row.at(column.metric) : row.at(column.block).at(column.metric);
}

std::string with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

std::string position_unit(const nlohmann::json& table) { return scenario_string(table, {"units", "position"}); }

std::string column_unit(const TableColumn& column, const std::string& position_unit) {
  switch (column.quantity) {
    case Quantity::kTime:
      return "s";
    case Quantity::kPosition:
      return position_unit;
    case Quantity::kVelocity:
      return position_unit.empty() ? "" : position_unit + "/s";
    case Quantity::kRatio:
    case Quantity::kCount:
      return "";
  }
  return "";
}

std::string format_statistic(const nlohmann::json& summary, const char* field, const char* format) {
  const nlohmann::json& v = summary.at(field);
  if (v.is_null()) return "–";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v.get<double>());
  return buffer;
}

std::string converged_text(const nlohmann::json& row) {
  const long runs = row.at("runs").get<long>();
  const long diverged = row.at("diverged_runs").get<long>();
  if (diverged == runs) return "diverged";
  char text[64];
  const double percent = 100.0 * row.at("converged_fraction").get<double>();
  if (diverged > 0) {
    std::snprintf(text, sizeof text, "%.0f %% (%ld of %ld diverged)", percent, diverged, runs);
  } else {
    std::snprintf(text, sizeof text, "%.0f %%", percent);
  }
  return text;
}

std::vector<std::string> convergence_warnings(const nlohmann::json& table) {
  std::vector<std::string> warnings;
  const std::string unit = column_unit(TableColumn{"", "", "", "", "", Quantity::kVelocity, ""}, position_unit(table));
  for (const nlohmann::json& row : table.at("rows")) {
    const long runs = row.at("runs").get<long>();
    if (row.at("converged_fraction").get<double>() > 0.0 || row.at("diverged_runs").get<long>() == runs) continue;
    std::string band = "its velocity band";
    if (row.contains("velocity_band")) {
      band = "the velocity band " + nlohmann::json(row.at("velocity_band")).dump() + (unit.empty() ? "" : " " + unit);
    }
    warnings.push_back(row.at("estimator").get<std::string>() + " (grid point " +
                       std::to_string(row.at("grid_index").get<int>()) + ") converged in 0 % of " +
                       std::to_string(runs) + " runs: its velocity error never stayed within " + band +
                       "; widen metrics.velocity_band to the noise's scale, or compare metrics.window's errors");
  }
  return warnings;
}

std::vector<GridValue> grid_values(const nlohmann::json& table, const nlohmann::json& row) {
  std::vector<GridValue> values;
  for (const auto& [path, value] : row.at("parameters").items()) {
    // A list of values names nothing; an object axis may carry a label and a unit.
    const std::string label = scenario_string(table, {"sweep", path, "label"});
    const std::string unit = scenario_string(table, {"sweep", path, "unit"});
    values.push_back({label.empty() ? path : label, unit, value});
  }
  return values;
}

}  // namespace stobench
