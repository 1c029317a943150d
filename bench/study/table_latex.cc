#include "bench/study/table_latex.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "bench/study/table_columns.h"

namespace stobench {
namespace {

/// A number in math mode, 3 significant digits, as 1.05 or $1.05\times10^{-2}$; "--" if null.
std::string latex_number(const nlohmann::json& v) {
  if (v.is_null()) return "--";
  const double x = v.get<double>();
  if (x == 0.0) return "0";
  const int exponent = static_cast<int>(std::floor(std::log10(std::fabs(x))));
  char buffer[64];
  if (exponent >= -2 && exponent <= 3) {
    std::snprintf(buffer, sizeof buffer, "%.3g", x);
    return buffer;
  }
  std::snprintf(buffer, sizeof buffer, "$%.3g\\times10^{%d}$", x / std::pow(10.0, exponent), exponent);
  return buffer;
}

/// The median, and beneath it the [5 %, 95 %] quantiles when the seeds spread.
std::string latex_cell(const nlohmann::json& summary) {
  const std::string median = latex_number(summary.at("median"));
  const nlohmann::json &q05 = summary.at("q05"), &q95 = summary.at("q95");
  if (q05.is_null() || q95.is_null() || q05 == q95) return median;
  return "\\shortstack{" + median + "\\\\{\\scriptsize[" + latex_number(q05) + ", " + latex_number(q95) + "]}}";
}

std::string unit_suffix(const std::string& unit) {
  if (unit.empty()) return "";
  return " [" + latex_escape(unit) + "]";
}

/// NAME as a \label key: what \ref{} can name as written (letters, digits, "_", "-", ".", ":").
std::string label_of(const std::string& name) {
  std::string key = name;
  for (char& c : key) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.' && c != ':') c = '-';
  }
  return key;
}

}  // namespace

std::string latex_escape(const std::string& text) {
  // The Greek letters axis labels use, which pdflatex's default fonts do not have as text.
  static const std::vector<std::pair<std::string, std::string>> greek = {
      {"α", "$\\alpha$"},      {"β", "$\\beta$"},   {"γ", "$\\gamma$"}, {"δ", "$\\delta$"}, {"Δ", "$\\Delta$"},
      {"ε", "$\\varepsilon$"}, {"λ", "$\\lambda$"}, {"μ", "$\\mu$"},    {"σ", "$\\sigma$"}, {"ω", "$\\omega$"}};
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    bool replaced = false;
    for (const auto& [letter, command] : greek) {
      if (text.compare(i, letter.size(), letter) == 0) {
        out += command;
        i += letter.size() - 1;
        replaced = true;
        break;
      }
    }
    if (replaced) continue;
    switch (c) {
      case '\\':
        out += "\\textbackslash{}";
        break;
      case '&':
      case '%':
      case '$':
      case '#':
      case '_':
      case '{':
      case '}':
        out += std::string("\\") + c;
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string table_latex(const nlohmann::json& table) {
  const std::vector<TableColumn> columns = table_columns(table);
  const std::string unit_of_position = position_unit(table);
  const std::string study = table.at("study").get<std::string>();
  const std::size_t width = columns.size() + 2;
  std::ostringstream out;
  out << "% stobench report --format latex: " << study << "; needs \\usepackage{booktabs}\n";
  out << "\\begin{table}\n\\centering\n\\small\n";
  out << "\\caption{" << latex_escape(study) << ": medians over " << table.at("seeds").at("count")
      << " seed(s) of the runs that did not diverge, with the 5--95~\\% range beneath when the seeds spread; "
         "$e_2$ velocity error, $e_1$ position error, $t_\\mathrm{conv}$ velocity convergence time, chattering "
         "$\\mathrm{TV}(\\hat{x}_2)/\\mathrm{TV}(x_2)$ after convergence.}\n";
  out << "\\label{tab:" << label_of(study) << "}\n";
  out << "\\begin{tabular}{l" << std::string(width - 1, 'r') << "}\n\\toprule\n";
  out << "estimator & converged";
  for (const TableColumn& c : columns) out << " & " << c.latex_heading << unit_suffix(column_unit(c, unit_of_position));
  out << " \\\\\n";
  int current_grid = -1;
  for (const nlohmann::json& row : table.at("rows")) {
    const int g = row.at("grid_index").get<int>();
    if (g != current_grid) {
      current_grid = g;
      out << "\\midrule\n";
      const std::vector<GridValue> point = grid_values(table, row);
      if (!point.empty()) {
        out << "\\multicolumn{" << width << "}{l}{";
        for (std::size_t i = 0; i < point.size(); ++i) {
          out << (i ? ", " : "") << latex_escape(point[i].name) << " = "
              << (point[i].value.is_string() ? latex_escape(point[i].value.get<std::string>())
                                             : latex_number(point[i].value));
          if (!point[i].unit.empty()) out << "~" << latex_escape(point[i].unit);
        }
        out << "} \\\\\n";
      }
    }
    out << latex_escape(row.at("estimator").get<std::string>()) << " & " << latex_escape(converged_text(row));
    for (const TableColumn& c : columns) out << " & " << latex_cell(column_summary(row, c));
    out << " \\\\\n";
  }
  out << "\\bottomrule\n\\end{tabular}\n\\end{table}\n";
  return out.str();
}

}  // namespace stobench
