#include "bench/study/table_csv.h"

#include <sstream>
#include <vector>

#include "bench/study/table_columns.h"

namespace stobench {
namespace {

/// A CSV field: quoted, with its quotes doubled, if it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

/// The shortest text that reads back as the table's double, bit for bit; empty if null.
std::string csv_number(const nlohmann::json& v) { return v.is_null() ? "" : v.dump(); }

}  // namespace

std::string table_csv(const nlohmann::json& table) {
  const std::vector<TableColumn> columns = table_columns(table);
  const std::string unit_of_position = position_unit(table);
  std::ostringstream out;
  const nlohmann::json& rows = table.at("rows");
  std::vector<std::string> header = {"grid_index"};
  if (!rows.empty()) {
    for (const GridValue& g : grid_values(table, rows.front())) header.push_back(with_unit(g.name, g.unit));
  }
  for (const char* name : {"estimator", "runs", "diverged_runs", "converged_fraction"}) header.push_back(name);
  for (const TableColumn& c : columns) {
    for (const char* field : {"median", "q05", "q95"})
      header.push_back(with_unit(c.key + "_" + field, column_unit(c, unit_of_position)));
  }
  for (std::size_t i = 0; i < header.size(); ++i) out << (i ? "," : "") << csv_field(header[i]);
  out << "\r\n";
  for (const nlohmann::json& row : rows) {
    out << row.at("grid_index").get<int>();
    for (const GridValue& g : grid_values(table, row))
      out << "," << (g.value.is_string() ? csv_field(g.value.get<std::string>()) : csv_number(g.value));
    out << "," << csv_field(row.at("estimator").get<std::string>()) << "," << row.at("runs").get<long>() << ","
        << row.at("diverged_runs").get<long>() << "," << csv_number(row.at("converged_fraction"));
    for (const TableColumn& c : columns) {
      for (const char* field : {"median", "q05", "q95"}) out << "," << csv_number(column_summary(row, c).at(field));
    }
    out << "\r\n";
  }
  return out.str();
}

}  // namespace stobench
