#pragma once
// Reading a logged run from CSV: time, position and input per joint, optionally velocity.
//
// Layout (one header line, then one row per sample; lines starting with '#' are comments):
//   1 joint:   t, q, u [, qdot]
//   n joints:  t, q0, ..., q{n-1}, u0, ..., u{n-1} [, qdot0, ..., qdot{n-1}]
// in any column order; other columns are ignored. A name may carry a unit in brackets,
// "q0 [deg]", converted to SI: t in s|ms; q in rad|deg|m|mm; qdot in rad/s|deg/s|m/s|mm/s; u in
// N|Nm|N m|mNm. Per-joint sign or scale conventions (an encoder counting the other way) come from
// LogReadOptions. A name without a unit is read in SI (s, rad or m, N m or N). The input u_k of a
// row is the force held over [t_k, t_{k+1}) (a zero-order hold, as a sampled controller applies
// it). Further named columns (LogReadOptions::extra_columns, e.g. a closed loop's reference "qg [m]")
// are read when the log has them, in SI by their unit. The '#' lines before the header are the
// log's comment (MotionLog::comment). A UTF-8 byte-order mark before the header is skipped. Every malformed input
// throws LogFormatError naming the line and column: a file that is not text, a last line without its end-of-line (a
// file cut while written), a missing column, a non-numeric or non-finite cell, a row of the wrong length, a duplicate
// row, time that does not increase, a gap in time. Numbers are never guessed.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace stobench {

/// A malformed log; what() names the source, line and column.
class LogFormatError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct LogReadOptions {
  std::vector<double> position_scale;  ///< per joint, multiplies q (and qdot), e.g. -1; empty: 1
  std::vector<double> input_scale;     ///< per joint, multiplies u; empty: 1
  /// A time step longer than this many median steps is a gap (a lost sample or a pause).
  double max_step_ratio = 1.5;
  /// Further columns to read, by name without the unit (not t, q.., u.., qdot..); each may be absent.
  std::vector<std::string> extra_columns{};

  void validate() const;
};

/// A logged run, in SI units; q[j][k] is joint j at sample k.
struct MotionLog {
  std::vector<double> t;
  std::vector<std::vector<double>> q;
  std::vector<std::vector<double>> u;
  std::vector<std::vector<double>> qdot;  ///< empty when the log has no velocity
  double step = 0.0;                      ///< the median sampling step [s]
  /// The extra_columns the log has, by name, in SI (the unit's factor, as for q or u).
  std::map<std::string, std::vector<double>> extra{};
  /// The '#' lines before the header, without the '#' and one space after it, joined by newlines.
  std::string comment{};

  int joints() const { return static_cast<int>(q.size()); }
  long samples() const { return static_cast<long>(t.size()); }
};

/// Parses CSV text; source names the file in error messages.
MotionLog parse_log_csv(const std::string& text, const std::string& source, const LogReadOptions& options = {});

/// Reads a CSV file (throws LogFormatError if it cannot be read).
MotionLog read_log_csv(const std::string& path, const LogReadOptions& options = {});

/// Writes a log in the layout above (SI units, 17 significant digits).
std::string log_to_csv(const MotionLog& log);

}  // namespace stobench
