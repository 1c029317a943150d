#pragma once
// Progress of a long fit: where identify is (FitProgress, reported as it runs), and the lines a
// terminal or a batch job's log shows of it (FitProgressLines).

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

namespace stobench {

/// Where a fit is: reported at the start of each stage and after each iteration of a solve.
struct FitProgress {
  int joint = 0;
  std::string law;     ///< the friction law being fitted
  std::string stage;   ///< the solve (as FitStage::name) or the step ("covariance")
  int iteration = -1;  ///< the solve's iteration (0: its start point); -1: a stage that is not a solve
  long samples = 0;    ///< the samples the stage uses
};

using FitProgressReport = std::function<void(const FitProgress&)>;

/// FitProgress as lines on a stream, for a terminal and a batch log alike: at most one line every
/// `interval` seconds, none before the first interval has passed (a short fit prints nothing), each
/// line self-contained (no carriage return, no bar):
///   stobench identify: progress: 12.3 s elapsed; joint 0, coulomb_viscous, simulation_error, pass 2,
///   iteration 14; 5598000 samples
class FitProgressLines {
 public:
  /// Seconds since the fit began (steady_clock from construction when empty).
  using Clock = std::function<double()>;

  explicit FitProgressLines(std::FILE* out, double interval_seconds = 5.0, Clock clock = {});

  void operator()(const FitProgress& progress);
  int lines_written() const { return lines_; }

  /// The line for `progress` at `elapsed` seconds, without its end-of-line.
  static std::string line(const FitProgress& progress, double elapsed);

 private:
  std::FILE* out_;
  double interval_;
  Clock clock_;
  double last_ = 0.0;  ///< when the last line was written (0: the start)
  int lines_ = 0;
};

}  // namespace stobench
