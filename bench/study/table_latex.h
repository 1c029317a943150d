#pragma once
// A results table as a LaTeX table a paper can \input: booktabs rules (\usepackage{booktabs}), one
// line per estimator, a sub-heading per grid point of a sweep, every column of table_columns.h with
// its unit, each value the median over seeds with its 5-95 % spread beneath when there are several.

#include <nlohmann/json.hpp>
#include <string>

namespace stobench {

/// The LaTeX text of TABLE (a parse_table result): a table environment with a caption and a label.
std::string table_latex(const nlohmann::json& table);

/// TEXT with LaTeX's special characters escaped, so it prints as written.
std::string latex_escape(const std::string& text);

}  // namespace stobench
