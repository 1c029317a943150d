// The CSV and LaTeX renderings of a results table (table_csv.h, table_latex.h), on a published
// table whose scenario is given a position unit and a labelled sweep axis here.
#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "bench/study/result_table.h"
#include "bench/study/table_csv.h"
#include "bench/study/table_latex.h"
#include "bench/study/table_report.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;
const fs::path kSource(STOBENCH_SOURCE_DIR);

/// The published friction-mismatch table (3 grid points, 9 estimators), with units and an axis
/// label put into its scenario, and an estimator label that needs escaping in both formats.
nlohmann::json labelled_table() {
  nlohmann::json table = load_table((kSource / "results/studies/friction_mismatch_lugre/table.json").string());
  table["scenario"]["units"] = {{"position", "m"}};
  table["scenario"]["sweep"]["plant.friction.static_friction"] = {
      {"values", {1.0, 1.5, 2.5}}, {"label", "static friction F_s"}, {"unit", "N"}};
  table["rows"][0]["estimator"] = "odd, \"quoted\" & 50% #1_x";
  return table;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

/// The fields of one CSV line (RFC 4180 quoting).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

TEST(TableCsv, OneLinePerRowWithEveryStatisticInFullPrecision) {
  const nlohmann::json table = labelled_table();
  const std::vector<std::string> lines = lines_of(table_csv(table));
  ASSERT_EQ(lines.size(), table["rows"].size() + 1);
  const std::vector<std::string> header = csv_fields(lines[0]);
  EXPECT_EQ(header[0], "grid_index");
  EXPECT_EQ(header[1], "static friction F_s [N]");
  EXPECT_EQ(header[2], "estimator");
  EXPECT_NE(std::find(header.begin(), header.end(), "rms_e2_q95 [m/s]"), header.end()) << lines[0];
  EXPECT_NE(std::find(header.begin(), header.end(), "t_conv_median [s]"), header.end()) << lines[0];
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_EQ(csv_fields(lines[i]).size(), header.size()) << lines[i];
  const std::vector<std::string> first = csv_fields(lines[1]);
  EXPECT_EQ(first[2], "odd, \"quoted\" & 50% #1_x");  // quoted, and read back as written
  // A value reads back as the table's double, bit for bit.
  const std::size_t column = std::find(header.begin(), header.end(), "rms_e2_q95 [m/s]") - header.begin();
  const std::vector<std::string> row5 = csv_fields(lines[6]);
  EXPECT_EQ(std::stod(row5[column]), table["rows"][5]["velocity"]["rms_after_convergence"]["q95"].get<double>());
  EXPECT_EQ(std::stod(row5[1]), table["rows"][5]["parameters"]["plant.friction.static_friction"].get<double>());
}

/// The number of '&' not escaped as '\&' in LINE.
int column_separators(const std::string& line) {
  int n = 0;
  for (std::size_t i = 0; i < line.size(); ++i) n += line[i] == '&' && (i == 0 || line[i - 1] != '\\');
  return n;
}

TEST(TableLatex, IsABooktabsTableWithUnitsSpreadAndConvergedFraction) {
  const nlohmann::json table = labelled_table();
  const std::string latex = table_latex(table);
  const std::vector<std::string> lines = lines_of(latex);
  // Environments open and close in order.
  std::vector<std::string> open;
  const std::regex environment(R"(\\(begin|end)\{(\w+)\})");
  for (std::sregex_iterator m(latex.begin(), latex.end(), environment), end; m != end; ++m) {
    if ((*m)[1] == "begin") {
      open.push_back((*m)[2]);
    } else {
      ASSERT_FALSE(open.empty()) << "\\end{" << (*m)[2] << "} closes nothing";
      EXPECT_EQ(open.back(), (*m)[2]);
      open.pop_back();
    }
  }
  EXPECT_TRUE(open.empty());
  // Braces balance (escaped ones aside).
  int depth = 0;
  for (std::size_t i = 0; i < latex.size(); ++i) {
    if (i > 0 && latex[i - 1] == '\\') continue;
    depth += latex[i] == '{';
    depth -= latex[i] == '}';
    ASSERT_GE(depth, 0) << "a } closes nothing at offset " << i;
  }
  EXPECT_EQ(depth, 0);
  // One cell per column in every row: "l" and one "r" per further column.
  const std::smatch spec = [&] {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(latex, m, std::regex(R"(\\begin\{tabular\}\{(lr+)\})"))) << latex;
    return m;
  }();
  const int width = static_cast<int>(spec[1].length());
  int rows = 0, grid_points = 0;
  for (const std::string& line : lines) {
    if (line.find("\\multicolumn{" + std::to_string(width) + "}") == 0) {
      ++grid_points;
      EXPECT_EQ(column_separators(line), 0) << line;
    } else if (line.size() > 2 && line.substr(line.size() - 2) == "\\\\" && line.find("\\caption") != 0) {
      ++rows;
      EXPECT_EQ(column_separators(line), width - 1) << line;
    }
  }
  EXPECT_EQ(rows, static_cast<int>(table["rows"].size()) + 1);  // and the heading
  EXPECT_EQ(grid_points, 3);
  for (const char* expected :
       {"\\toprule", "\\midrule", "\\bottomrule", "RMS $e_2$ [m/s]", "max $e_1$ [m]", "$t_\\mathrm{conv}$ [s]",
        "static friction F\\_s = 1.5~N", "\\label{tab:friction_mismatch_lugre}",
        "odd, \"quoted\" \\& 50\\% \\#1\\_x & 100 \\%"}) {
    EXPECT_NE(latex.find(expected), std::string::npos) << expected << " in\n" << latex;
  }
}

TEST(TableLatex, ASpreadOverSeedsIsShownBeneathTheMedian) {
  nlohmann::json table = labelled_table();
  nlohmann::json& rms = table["rows"][1]["velocity"]["rms_after_convergence"];
  rms["median"] = 0.0105;
  rms["q05"] = 0.00101;
  rms["q95"] = 2.5e-7;
  const std::string latex = table_latex(table);
  EXPECT_NE(latex.find("\\shortstack{0.0105\\\\{\\scriptsize[$1.01\\times10^{-3}$, $2.5\\times10^{-7}$]}}"),
            std::string::npos)
      << latex;
}

TEST(TableLatex, EscapesEverySpecialCharacterAndTheGreekOfAxisLabels) {
  EXPECT_EQ(latex_escape("a_b%c&d#e$f{g}h~i^j\\k"),
            "a\\_b\\%c\\&d\\#e\\$f\\{g\\}h\\textasciitilde{}i\\textasciicircum{}j\\textbackslash{}k");
  EXPECT_EQ(latex_escape("sampling interval δ, noise σ"), "sampling interval $\\delta$, noise $\\sigma$");
}

TEST(TableReport, RendersTheNamedFormatAndRejectsOthers) {
  const nlohmann::json table = labelled_table();
  EXPECT_EQ(render_table(table, "markdown"), table_markdown(table));
  EXPECT_EQ(render_table(table, "csv"), table_csv(table));
  EXPECT_EQ(render_table(table, "latex"), table_latex(table));
  EXPECT_THROW(render_table(table, "html"), std::invalid_argument);
  // The Markdown shares the column model: the same headings with the same units.
  EXPECT_NE(table_markdown(table).find("| RMS e2 [m/s] |"), std::string::npos) << table_markdown(table);
  EXPECT_NE(table_markdown(table).find("**grid point 1:** static friction F_s = 1.5 N"), std::string::npos);
}

TEST(TableReport, BadUnitsOrParametersAreErrorsNamingTheirPath) {
  nlohmann::json table = labelled_table();
  table["scenario"]["units"]["position"] = 3;
  for (const std::string& format : table_formats()) {
    try {
      render_table(table, format);
      ADD_FAILURE() << format << " rendered a table whose position unit is a number";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("$.scenario.units.position: expected a string"), std::string::npos)
          << e.what();
    }
  }
  // A swept value that is neither a number nor a category (a string) is refused by the reader, before a
  // renderer reads it.
  table = labelled_table();
  table["rows"][2]["parameters"]["plant.friction.static_friction"] = true;
  try {
    parse_table(table.dump(), "t.json");
    ADD_FAILURE() << "a row with a boolean parameter was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("$.rows[2].parameters[\"plant.friction.static_friction\"]"), std::string::npos)
        << e.what();
  }
}

TEST(TableReport, TheCommandLineTakesAFormat) {
  const std::string table = (kSource / "results/studies/paper_example/table.json").string();
  const auto csv =
      testing::run_command(std::string(STOBENCH_BINARY) + " report --format csv " + testing::shell_quote(table));
  EXPECT_EQ(csv.exit_code, 0) << csv.output;
  EXPECT_EQ(csv.output.rfind("grid_index,estimator,", 0), 0u) << csv.output;
  const auto bad =
      testing::run_command(std::string(STOBENCH_BINARY) + " report --format html " + testing::shell_quote(table));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("--format"), std::string::npos) << bad.output;
}

// Every published study table, as LaTeX, compiles in a plain article with booktabs.
TEST(TableLatex, EveryPublishedTableCompilesWithPdflatex) {
  if (std::string(STOBENCH_PDFLATEX).empty()) {
    GTEST_SKIP() << "pdflatex is not installed (Debian texlive-latex-base, texlive-latex-recommended): the LaTeX is "
                    "checked structurally only";
  }
  const fs::path dir = fs::temp_directory_path() / ("stobench_latex_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream document(dir / "paper.tex");
  document << "\\documentclass{article}\n\\usepackage[utf8]{inputenc}\n\\usepackage{booktabs}\n"
              "\\usepackage[a4paper,landscape,margin=1cm]{geometry}\n\\begin{document}\n";
  int tables = 0;
  for (const auto& entry : fs::directory_iterator(kSource / "results/studies")) {
    const fs::path path = entry.path() / "table.json";
    if (!fs::exists(path)) continue;
    const std::string name = "table" + std::to_string(tables++) + ".tex";
    std::ofstream(dir / name) << table_latex(load_table(path.string()));
    document << "\\input{" << name << "}\\clearpage\n";
  }
  std::ofstream(dir / "labelled.tex") << table_latex(labelled_table());
  document << "\\input{labelled.tex}\n\\end{document}\n";
  document.close();
  ASSERT_GT(tables, 0);
  const auto r = testing::run_command("cd " + testing::shell_quote(dir.string()) +
                                      " && " STOBENCH_PDFLATEX " -interaction=nonstopmode -halt-on-error paper.tex");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "paper.pdf"));
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
}  // namespace stobench
