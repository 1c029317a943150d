#pragma once
// SIGINT and SIGTERM as a stop request for a long command: the first sets the flag the running
// work looks at every few thousand samples (stobench/plants/stop_request.h), so a study drops the
// cells in progress within milliseconds, keeps the finished ones, and exits with the shell's code
// for that signal, 128 + its number: 130 for SIGINT, 143 for SIGTERM. A second one stops the
// process at once with that code, for what was finished is already on disk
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
