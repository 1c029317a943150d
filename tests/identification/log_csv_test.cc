#include "identification/log_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

namespace stobench {
namespace {

std::string bad_log(const std::string& name) { return std::string(STOBENCH_TEST_DATA_DIR) + "/bad_logs/" + name; }

struct BadLog {
  const char* file;
  const char* where;  ///< the line and column the message must name
  const char* what;   ///< and the problem
  /// What gtest prints for the case (ctest -N, a failure) instead of its bytes.
  friend void PrintTo(const BadLog& c, std::ostream* os) { *os << c.file; }
};

class BadLogTest : public ::testing::TestWithParam<BadLog> {};

TEST_P(BadLogTest, NamesLineColumnAndProblem) {
  const BadLog& c = GetParam();
  try {
    read_log_csv(bad_log(c.file));
    FAIL() << c.file << " was read without an error";
  } catch (const LogFormatError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(c.file), std::string::npos) << message;
    EXPECT_NE(message.find(c.where), std::string::npos) << message;
    EXPECT_NE(message.find(c.what), std::string::npos) << message;
  }
}

// Line and column counted from 1, the header being line 1, as an editor shows them.
INSTANTIATE_TEST_SUITE_P(
    Corpus, BadLogTest,
    ::testing::Values(BadLog{"missing_u.csv", "line 1", "missing column u"},
                      BadLog{"missing_q1.csv", "line 1, column 4 (u1)", "no position column q1"},
                      BadLog{"missing_time.csv", "line 1", "missing column t"},
                      BadLog{"non_numeric.csv", "line 4, column 2 (q)", "'abc' is not a number"},
                      BadLog{"nan_cell.csv", "line 3, column 3 (u)", "not a finite number"},
                      BadLog{"inf_cell.csv", "line 4, column 2 (q)", "not a finite number"},
                      BadLog{"time_not_increasing.csv", "line 5, column 1 (t)", "does not increase"},
                      BadLog{"duplicate_row.csv", "line 4", "duplicate row (identical to line 3)"},
                      BadLog{"gap.csv", "line 6, column 1 (t)", "gap of"},
                      BadLog{"short_row.csv", "line 3, column 3 (u)", "row has 2 cells, the header 3"},
                      BadLog{"unknown_unit.csv", "line 1, column 2", "unknown unit 'furlong'"},
                      BadLog{"blank_line_inside.csv", "line 4", "blank line inside the data"},
                      BadLog{"duplicate_column.csv", "line 1, column 4 (q)", "duplicate column (also column 2)"},
                      BadLog{"mixed_names.csv", "line 1", "mixes single-joint names"},
                      BadLog{"no_header.csv", "line 1", "no header line"},
                      // Cut while written: the last u would read as 0.24 where 2.4e-16 was being written.
                      BadLog{"truncated_last_line.csv", "line 5", "the last line has no end-of-line"},
                      // NUL and other control bytes: named by code, never echoed.
                      BadLog{"binary.csv", "line 3", "not a text CSV file (byte 0x00 at offset 23)"}),
    [](const ::testing::TestParamInfo<BadLog>& info) {
      std::string name = info.param.file;
      return name.substr(0, name.find('.'));
    });

TEST(LogCsv, ABinaryFileIsNamedWithoutItsBytes) {
  try {
    parse_log_csv(std::string("t,q,u\n\x89PNG\x1a\n\0\0", 14), "image.png");
    FAIL() << "a binary file was read";
  } catch (const LogFormatError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message, "image.png: line 2: not a text CSV file (byte 0x1a at offset 10); give the log as CSV text");
  }
}

TEST(LogCsv, AByteOrderMarkIsSkippedAndOnlyTheLastLineNeedsItsEndOfLine) {
  const std::string rows = "0, 0.5, 1\n0.01, 0.25, 2\n0.02, 0.125, 3";
  const MotionLog log = parse_log_csv("\xEF\xBB\xBFt, q, u\n" + rows + "\n", "bom.csv");
  ASSERT_EQ(log.samples(), 3);
  EXPECT_EQ(log.q[0][2], 0.125);
  // A trailing comment or blank line without an end-of-line does not cut a sample.
  EXPECT_EQ(parse_log_csv("t, q, u\n" + rows + "\n# end", "comment.csv").samples(), 3);
  EXPECT_EQ(parse_log_csv("t, q, u\n" + rows + "\n  ", "blank.csv").samples(), 3);
  EXPECT_THROW(parse_log_csv("t, q, u\n" + rows, "cut.csv"), LogFormatError);
}

TEST(LogCsv, UnitsScalesAndColumnOrderOfATwoJointLog) {
  const std::string text =
      "# a comment before the header\n"
      "u1 [mNm], t [ms], q0 [deg], u0, q1 [mm], extra\n"
      "1000, 0, 180, 2, 1, x\n"
      "2000, 1, 90, 3, 2, y\n"
      "3000, 2, 0, 4, 3, z\n";
  const MotionLog log = parse_log_csv(
      text, "two_joint", {.position_scale = {-1.0, 1.0}, .input_scale = {1.0, 2.0}, .max_step_ratio = 1.5});
  ASSERT_EQ(log.joints(), 2);
  ASSERT_EQ(log.samples(), 3);
  EXPECT_TRUE(log.qdot.empty());
  // Exact conversions: 1 ms = 1e-3 s, 180 deg = π rad (the sign flipped by position_scale),
  // 1000 mNm = 1 N m (doubled by input_scale), 1 mm = 1e-3 m.
  EXPECT_DOUBLE_EQ(log.t[1], 1e-3);
  EXPECT_DOUBLE_EQ(log.step, 1e-3);
  EXPECT_DOUBLE_EQ(log.q[0][0], -std::numbers::pi);
  EXPECT_DOUBLE_EQ(log.q[1][2], 3e-3);
  EXPECT_DOUBLE_EQ(log.u[0][1], 3.0);
  EXPECT_DOUBLE_EQ(log.u[1][0], 2.0);
}

TEST(LogCsv, WrittenLogReadsBackExactly) {
  MotionLog log;
  log.t = {0.0, 0.1, 0.2, 0.3};
  log.q = {{0.1, 1.0 / 3.0, -2.5e-7, 4.0}};
  log.u = {{1.0, -1.0, std::numbers::pi, 0.0}};
  log.qdot = {{0.0, 1.0, 2.0, 3.0}};
  const MotionLog back = parse_log_csv(log_to_csv(log), "round_trip");
  // 17 significant digits represent every double exactly.
  EXPECT_EQ(back.t, log.t);
  EXPECT_EQ(back.q, log.q);
  EXPECT_EQ(back.u, log.u);
  EXPECT_EQ(back.qdot, log.qdot);
}

TEST(LogCsv, RejectsAScaleForTheWrongNumberOfJoints) {
  EXPECT_THROW(
      parse_log_csv("t,q,u\n0,0,0\n1,1,1\n2,2,2\n", "one_joint", {.position_scale = {1.0, 1.0}, .input_scale = {}}),
      std::invalid_argument);
}

TEST(LogCsv, ExtraColumnsAreReadInSIAndTheLeadingCommentIsKept) {
  LogReadOptions options;
  options.extra_columns = {"qg", "pulses", "absent"};
  const std::string text =
      "# {\"kp\": 1,\n#  \"kv\": 2}\nt, qg [mm], q, u, pulses, other\n0, 1, 0, 0, 5, 9\n0.1, 2, 0, 0, 0, 9\n"
      "# a comment among the rows is not the leading comment\n0.2, 3, 0, 0, 5, 9\n";
  const MotionLog log = parse_log_csv(text, "x.csv", options);
  EXPECT_EQ(log.comment, "{\"kp\": 1,\n \"kv\": 2}");
  ASSERT_EQ(log.extra.size(), 2u);  // "absent" is not in the log; "other" was not asked for
  EXPECT_EQ(log.extra.at("qg"), (std::vector<double>{1e-3, 2e-3, 3e-3}));
  EXPECT_EQ(log.extra.at("pulses"), (std::vector<double>{5.0, 0.0, 5.0}));
  EXPECT_TRUE(parse_log_csv(text, "x.csv").extra.empty());
  options.extra_columns = {"q"};
  EXPECT_THROW(parse_log_csv(text, "x.csv", options), std::invalid_argument);  // one of the log's own columns
}

}  // namespace
}  // namespace stobench
