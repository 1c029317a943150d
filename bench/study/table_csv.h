#pragma once
// A results table as CSV (RFC 4180) for spreadsheets: one line per (grid point, estimator), the
// swept parameters and every column of table_columns.h as median, 5 % and 95 % quantile.

#include <nlohmann/json.hpp>
#include <string>

namespace stobench {

/// The CSV text of TABLE (a parse_table result); an empty cell is a statistic no run gave.
std::string table_csv(const nlohmann::json& table);

}  // namespace stobench
