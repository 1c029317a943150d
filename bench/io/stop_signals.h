#pragma once
// SIGINT and SIGTERM as a stop request for a long command: the first asks it to stop after the
// work in progress (what it finished is kept, and it exits with the shell's code for that signal,
// 128 + its number: 130 for SIGINT, 143 for SIGTERM); a second one stops the process at once with
// that code, for the work in progress may take long and what was finished is already on disk
// (write_file_atomically's temporaries are removed by the next run).

#include <atomic>

namespace stobench {

/// Installs the handlers for its lifetime (one at a time), then restores the defaults.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// Set by the first signal.
  const std::atomic<bool>* requested() const;
  /// The first signal received (0 if none).
  int received() const;
};

}  // namespace stobench
