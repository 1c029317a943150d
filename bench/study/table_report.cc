#include "bench/study/table_report.h"

#include <stdexcept>

#include "bench/study/result_table.h"
#include "bench/study/table_csv.h"
#include "bench/study/table_latex.h"

namespace stobench {

const std::vector<std::string>& table_formats() {
  static const std::vector<std::string> formats = {"markdown", "csv", "latex"};
  return formats;
}

std::string render_table(const nlohmann::json& table, const std::string& format) {
  if (format == "markdown") return table_markdown(table);
  if (format == "csv") return table_csv(table);
  if (format == "latex") return table_latex(table);
  throw std::invalid_argument("unknown table format \"" + format + "\"; use markdown, csv or latex");
}

}  // namespace stobench
