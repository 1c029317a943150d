#pragma once
// Progress of a long job on standard error: on a terminal, a bar with ETA redrawn in place; in a
// log (a batch job's output, CI), one plain line at each tenth of the work, never a carriage return.

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace stobench {

enum class ProgressStyle {
  kNone,   ///< silent
  kBar,    ///< a bar redrawn in place with "\r", at most ten times a second
  kLines,  ///< a line per tenth done: "label: 12/40 (30 %), 4 s elapsed, ETA 9 s"
};

class ProgressBar {
 public:
  /// total: the work units; out: where to write (standard error but in tests).
  ProgressBar(std::string label, long total, ProgressStyle style, std::FILE* out = stderr);
  /// kBar when standard error is a terminal, kLines otherwise.
  static ProgressStyle style_for_stderr();

  /// One unit done (thread-safe).
  void advance();
  /// Draws the final state of the bar and ends its line.
  void finish();

 private:
  void draw_bar(bool final);
  void write_line();

  std::string label_;
  long total_;
  long done_ = 0;
  int tenths_written_ = 0;  ///< kLines: the tenths of total_ already reported
  ProgressStyle style_;
  std::FILE* out_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace stobench
