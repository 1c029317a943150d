#pragma once
// A progress bar with ETA on the terminal (stderr); silent when stderr is not a terminal, so logs
// and CI output stay clean.

#include <chrono>
#include <mutex>
#include <string>

namespace stobench {

class ProgressBar {
 public:
  /// total: the work units; enabled: draw at all (default: only when stderr is a terminal).
  ProgressBar(std::string label, long total, bool enabled);
  static bool stderr_is_terminal();

  /// One unit done (thread-safe); redraws at most ten times a second.
  void advance();
  /// Draws the final state and ends the line.
  void finish();

 private:
  void draw(bool final);

  std::string label_;
  long total_;
  long done_ = 0;
  bool enabled_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace stobench
