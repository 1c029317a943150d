#include "identification/log_csv.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

enum class Quantity { kTime, kPosition, kVelocity, kInput, kExtra };

struct Column {
  Quantity quantity;
  int joint;     ///< for kExtra: the index in LogReadOptions::extra_columns
  double to_si;  ///< the unit's factor to SI
};

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

class ErrorAt {
 public:
  explicit ErrorAt(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void line(long line, const std::string& what) const {
    throw LogFormatError(source_ + ": line " + std::to_string(line) + ": " + what);
  }
  [[noreturn]] void cell(long line, int column, const std::string& name, const std::string& what) const {
    throw LogFormatError(source_ + ": line " + std::to_string(line) + ", column " + std::to_string(column) + " (" +
                         name + "): " + what);
  }

 private:
  std::string source_;
};

/// The SI factor of a unit for a quantity, or nothing if the unit does not fit it.
std::optional<double> unit_factor(Quantity quantity, const std::string& unit) {
  static const std::map<std::string, double> time = {{"s", 1.0}, {"ms", 1e-3}};
  static const std::map<std::string, double> position = {
      {"rad", 1.0}, {"deg", std::numbers::pi / 180.0}, {"m", 1.0}, {"mm", 1e-3}};
  static const std::map<std::string, double> velocity = {
      {"rad/s", 1.0}, {"deg/s", std::numbers::pi / 180.0}, {"m/s", 1.0}, {"mm/s", 1e-3}};
  static const std::map<std::string, double> input = {
      {"N", 1.0}, {"Nm", 1.0}, {"N m", 1.0}, {"N*m", 1.0}, {"mNm", 1e-3}};
  const std::map<std::string, double>& table = quantity == Quantity::kTime       ? time
                                               : quantity == Quantity::kPosition ? position
                                               : quantity == Quantity::kVelocity ? velocity
                                                                                 : input;
  const auto it = table.find(unit);
  if (it == table.end()) return std::nullopt;
  return it->second;
}

/// The SI factor of the unit of an extra column: whichever quantity's unit it is.
std::optional<double> any_unit_factor(const std::string& unit) {
  for (const Quantity quantity : {Quantity::kTime, Quantity::kPosition, Quantity::kVelocity, Quantity::kInput}) {
    if (const auto factor = unit_factor(quantity, unit)) return factor;
  }
  return std::nullopt;
}

/// "q3" -> joint 3 of "q"; "q" -> joint -1 (the single-joint name); anything else: nothing.
std::optional<std::pair<Quantity, int>> parse_name(const std::string& name) {
  static const std::pair<const char*, Quantity> prefixes[] = {
      {"qdot", Quantity::kVelocity}, {"q", Quantity::kPosition}, {"u", Quantity::kInput}};
  if (name == "t") return std::pair{Quantity::kTime, -1};
  for (const auto& [prefix, quantity] : prefixes) {
    const std::string p(prefix);
    if (name.rfind(p, 0) != 0) continue;
    const std::string rest = name.substr(p.size());
    if (rest.empty()) return std::pair{quantity, -1};
    if (std::all_of(rest.begin(), rest.end(), [](char c) { return c >= '0' && c <= '9'; }) && rest.size() < 4) {
      return std::pair{quantity, std::stoi(rest)};
    }
  }
  return std::nullopt;
}

/// The line (from 1) on which byte offset of text stands.
long line_of(std::string_view text, std::size_t offset) {
  return 1 + static_cast<long>(std::count(text.begin(), text.begin() + static_cast<long>(offset), '\n'));
}

/// A CSV log is text: a control byte other than tab, CR and LF (a NUL above all) means another
/// kind of file, named without echoing its bytes.
void require_text(std::string_view text, const ErrorAt& error) {
  const auto binary = std::find_if(text.begin(), text.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return (byte < 0x20 && c != '\t' && c != '\n' && c != '\r') || byte == 0x7f;
  });
  if (binary == text.end()) return;
  const auto offset = static_cast<std::size_t>(binary - text.begin());
  char code[8];
  std::snprintf(code, sizeof code, "0x%02x", static_cast<unsigned>(static_cast<unsigned char>(*binary)));
  error.line(line_of(text, offset), "not a text CSV file (byte " + std::string(code) + " at offset " +
                                        std::to_string(offset) + "); give the log as CSV text");
}

/// The last row must end with its end-of-line: a file cut while it was written ends inside a
/// number ("2.4e-16" read as 2.4), so a line without one is not a sample.
void require_complete_last_line(std::string_view text, const ErrorAt& error) {
  if (text.empty() || text.back() == '\n') return;
  const std::size_t start = text.rfind('\n') == std::string_view::npos ? 0 : text.rfind('\n') + 1;
  const std::string last = trim(std::string(text.substr(start)));
  if (last.empty() || last[0] == '#') return;
  error.line(line_of(text, start),
             "the last line has no end-of-line, so the file may have been cut while it was written; a line "
             "without its end-of-line is not a sample (end the file with a newline if the row is complete)");
}

}  // namespace

void LogReadOptions::validate() const {
  for (std::size_t j = 0; j < position_scale.size(); ++j) {
    require(std::isfinite(position_scale[j]) && position_scale[j] != 0.0, "log.position_scale[" + std::to_string(j) +
                                                                              "] must be finite and non-zero, got " +
                                                                              describe_value(position_scale[j]));
  }
  for (std::size_t j = 0; j < input_scale.size(); ++j) {
    require(std::isfinite(input_scale[j]) && input_scale[j] != 0.0, "log.input_scale[" + std::to_string(j) +
                                                                        "] must be finite and non-zero, got " +
                                                                        describe_value(input_scale[j]));
  }
  require(std::isfinite(max_step_ratio) && max_step_ratio > 1.0,
          "log.max_step_ratio must be > 1, got " + describe_value(max_step_ratio));
  for (const std::string& name : extra_columns) {
    require(!name.empty() && name.find('[') == std::string::npos && !parse_name(name),
            "log.extra_columns: '" + name + "' must be a column name without its unit, other than t, q, u and qdot");
  }
}

MotionLog parse_log_csv(const std::string& text, const std::string& source, const LogReadOptions& options) {
  options.validate();
  const ErrorAt error(source);
  std::string_view body(text);
  if (body.starts_with("\xEF\xBB\xBF")) body.remove_prefix(3);  // a UTF-8 byte-order mark, as spreadsheets write
  require_text(body, error);
  require_complete_last_line(body, error);
  std::istringstream in{std::string(body)};
  std::string line;
  long line_number = 0;

  // The header: the first line that is neither blank nor a comment.
  std::vector<std::string> names;
  std::string comment;
  while (std::getline(in, line)) {
    ++line_number;
    const std::string trimmed = trim(line);
    if (!trimmed.empty() && trimmed[0] == '#') {
      const std::string text = trimmed.substr(trimmed.size() > 1 && trimmed[1] == ' ' ? 2 : 1);
      comment += (comment.empty() ? "" : "\n") + text;
    }
    if (trimmed.empty() || trimmed[0] == '#') continue;
    names = split_cells(line);
    break;
  }
  if (names.empty()) error.line(line_number, "no header line; expected columns t, q, u (or t, q0.., u0..)");
  const long header_line = line_number;

  std::vector<std::optional<Column>> columns(names.size());
  std::map<std::pair<Quantity, int>, int> index;  // (quantity, joint) -> column
  bool single_joint_names = false, numbered_names = false;
  for (std::size_t c = 0; c < names.size(); ++c) {
    std::string name = names[c], unit;
    const auto bracket = name.find('[');
    if (bracket != std::string::npos) {
      if (name.back() != ']') error.cell(header_line, c + 1, names[c], "unit must be written as NAME [UNIT]");
      unit = trim(name.substr(bracket + 1, name.size() - bracket - 2));
      name = trim(name.substr(0, bracket));
    }
    const auto parsed = parse_name(name);
    if (!parsed) {
      const auto extra = std::find(options.extra_columns.begin(), options.extra_columns.end(), name);
      if (extra == options.extra_columns.end()) continue;  // not one of ours: ignored, as documented
      const auto factor = unit.empty() ? std::optional<double>(1.0) : any_unit_factor(unit);
      if (!factor) error.cell(header_line, c + 1, names[c], "unknown unit '" + unit + "'");
      const int e = static_cast<int>(extra - options.extra_columns.begin());
      const std::pair key{Quantity::kExtra, e};
      if (index.count(key))
        error.cell(header_line, c + 1, names[c],
                   "duplicate column (also column " + std::to_string(index[key] + 1) + ")");
      index[key] = static_cast<int>(c);
      columns[c] = Column{Quantity::kExtra, e, *factor};
      continue;
    }
    const auto [quantity, joint] = *parsed;
    double factor = 1.0;
    if (!unit.empty()) {
      const auto f = unit_factor(quantity, unit);
      if (!f) error.cell(header_line, c + 1, names[c], "unknown unit '" + unit + "' for this column");
      factor = *f;
    }
    if (quantity != Quantity::kTime) (joint < 0 ? single_joint_names : numbered_names) = true;
    const std::pair key{quantity, std::max(joint, 0)};
    if (index.count(key))
      error.cell(header_line, c + 1, names[c], "duplicate column (also column " + std::to_string(index[key] + 1) + ")");
    index[key] = static_cast<int>(c);
    columns[c] = Column{quantity, std::max(joint, 0), factor};
  }
  if (single_joint_names && numbered_names) {
    error.line(header_line, "mixes single-joint names (q, u, qdot) with numbered ones (q0, u0, ...)");
  }
  if (!index.count({Quantity::kTime, 0})) error.line(header_line, "missing column t");
  int joints = 0;
  while (index.count({Quantity::kPosition, joints})) ++joints;
  if (joints == 0) error.line(header_line, std::string("missing column ") + (numbered_names ? "q0" : "q"));
  const auto joint_name = [&](const char* prefix, int j) {
    return single_joint_names ? std::string(prefix) : std::string(prefix) + std::to_string(j);
  };
  const bool has_velocity = index.count({Quantity::kVelocity, 0}) > 0;
  for (const auto& [key, c] : index) {
    if (key.first != Quantity::kTime && key.first != Quantity::kExtra && key.second >= joints) {
      error.cell(header_line, c + 1, names[c],
                 "joint " + std::to_string(key.second) + " has no position column " + joint_name("q", key.second) +
                     " (joints must be numbered from 0)");
    }
  }
  for (int j = 0; j < joints; ++j) {
    if (!index.count({Quantity::kInput, j})) error.line(header_line, "missing column " + joint_name("u", j));
    if (has_velocity && !index.count({Quantity::kVelocity, j})) {
      error.line(header_line, "missing column " + joint_name("qdot", j) + " (velocity is logged for joint 0)");
    }
  }
  const auto scale = [](const std::vector<double>& s, int j) { return s.empty() ? 1.0 : s[j]; };
  require(options.position_scale.empty() || static_cast<int>(options.position_scale.size()) == joints,
          "log.position_scale has " + std::to_string(options.position_scale.size()) + " entries; the log has " +
              std::to_string(joints) + " joints");
  require(options.input_scale.empty() || static_cast<int>(options.input_scale.size()) == joints,
          "log.input_scale has " + std::to_string(options.input_scale.size()) + " entries; the log has " +
              std::to_string(joints) + " joints");

  MotionLog log;
  log.comment = comment;
  for (const auto& [key, c] : index) {
    if (key.first == Quantity::kExtra) log.extra[options.extra_columns[static_cast<std::size_t>(key.second)]];
  }
  log.q.assign(joints, {});
  log.u.assign(joints, {});
  if (has_velocity) log.qdot.assign(joints, {});
  std::vector<long> row_lines;
  std::vector<std::string> previous_cells;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty()) {
      // Only trailing blank lines are allowed: a blank line inside the data is a lost row.
      std::string rest, more;
      while (std::getline(in, more)) rest += trim(more);
      if (!rest.empty()) error.line(line_number, "blank line inside the data");
      break;
    }
    if (trim(line)[0] == '#') continue;
    const std::vector<std::string> cells = split_cells(line);
    if (cells.size() != names.size()) {
      const int column = static_cast<int>(std::min(cells.size(), names.size())) + 1;
      error.cell(line_number, column, column <= static_cast<int>(names.size()) ? names[column - 1] : "extra",
                 "row has " + std::to_string(cells.size()) + " cells, the header " + std::to_string(names.size()));
    }
    if (cells == previous_cells)
      error.line(line_number, "duplicate row (identical to line " + std::to_string(row_lines.back()) + ")");
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (!columns[c]) continue;
      const std::string& cell = cells[c];
      char* end = nullptr;
      const double value = cell.empty() ? 0.0 : std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size()) {
        error.cell(line_number, c + 1, names[c], "'" + cell + "' is not a number");
      }
      if (!std::isfinite(value)) error.cell(line_number, c + 1, names[c], "'" + cell + "' is not a finite number");
      const Column& col = *columns[c];
      switch (col.quantity) {
        case Quantity::kTime:
          if (!log.t.empty() && value * col.to_si <= log.t.back()) {
            error.cell(line_number, c + 1, names[c],
                       "time " + cell + " does not increase (line " + std::to_string(row_lines.back()) + " has " +
                           previous_cells[c] + ")");
          }
          log.t.push_back(value * col.to_si);
          break;
        case Quantity::kPosition:
          log.q[col.joint].push_back(value * col.to_si * scale(options.position_scale, col.joint));
          break;
        case Quantity::kVelocity:
          log.qdot[col.joint].push_back(value * col.to_si * scale(options.position_scale, col.joint));
          break;
        case Quantity::kInput:
          log.u[col.joint].push_back(value * col.to_si * scale(options.input_scale, col.joint));
          break;
        case Quantity::kExtra:
          log.extra[options.extra_columns[static_cast<std::size_t>(col.joint)]].push_back(value * col.to_si);
          break;
      }
    }
    row_lines.push_back(line_number);
    previous_cells = cells;
  }
  if (log.t.size() < 3)
    error.line(line_number, "the log has " + std::to_string(log.t.size()) + " rows; at least 3 are needed");

  std::vector<double> steps(log.t.size() - 1);
  for (std::size_t k = 1; k < log.t.size(); ++k) steps[k - 1] = log.t[k] - log.t[k - 1];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  log.step = sorted[sorted.size() / 2];
  const int time_column = index[{Quantity::kTime, 0}] + 1;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (steps[k] > options.max_step_ratio * log.step) {
      error.cell(row_lines[k + 1], time_column, names[time_column - 1],
                 "gap of " + describe_value(steps[k]) + " s after line " + std::to_string(row_lines[k]) +
                     ", more than " + describe_value(options.max_step_ratio) + " times the median step " +
                     describe_value(log.step) + " s");
    }
  }
  return log;
}

MotionLog read_log_csv(const std::string& path, const LogReadOptions& options) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw LogFormatError(path + ": cannot be opened for reading");
  std::ostringstream text;
  text << file.rdbuf();
  return parse_log_csv(text.str(), path, options);
}

std::string log_to_csv(const MotionLog& log) {
  const int n = log.joints();
  const auto name = [n](const char* prefix, int j) {
    return n == 1 ? std::string(prefix) : std::string(prefix) + std::to_string(j);
  };
  std::ostringstream out;
  out.precision(17);
  out << "t [s]";
  for (int j = 0; j < n; ++j) out << "," << name("q", j) << " [rad]";
  for (int j = 0; j < n; ++j) out << "," << name("u", j) << " [N m]";
  for (int j = 0; j < static_cast<int>(log.qdot.size()); ++j) out << "," << name("qdot", j) << " [rad/s]";
  out << "\n";
  for (long k = 0; k < log.samples(); ++k) {
    out << log.t[k];
    for (int j = 0; j < n; ++j) out << "," << log.q[j][k];
    for (int j = 0; j < n; ++j) out << "," << log.u[j][k];
    for (const auto& v : log.qdot) out << "," << v[k];
    out << "\n";
  }
  return out.str();
}

}  // namespace stobench
