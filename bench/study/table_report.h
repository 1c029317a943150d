#pragma once
// A results table in the format `stobench report --format` names: markdown (result_table.h),
// csv (table_csv.h) or latex (table_latex.h).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stobench {

/// The formats render_table knows, the default first.
const std::vector<std::string>& table_formats();

/// TABLE (a parse_table result) as FORMAT, one of table_formats(); std::invalid_argument otherwise.
std::string render_table(const nlohmann::json& table, const std::string& format);

}  // namespace stobench
