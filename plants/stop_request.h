#pragma once
// A request to stop a long run from outside it (a signal handler sets the flag, say): the sampling
// loop (sampled_run.h) and the bench's estimator loops look at it every kSamplesBetweenChecks
// samples and end the run by throwing RunStopped, which the caller catches as "not finished"
// rather than as an error. Looking costs one relaxed atomic load per block of samples, nothing per
// sample.

#include <atomic>
#include <cstddef>
#include <stdexcept>

namespace stobench {

/// Thrown out of a run whose StopRequest was set; the run's partial results are discarded.
struct RunStopped : std::runtime_error {
  RunStopped() : std::runtime_error("the run was stopped before its end (a stop was requested)") {}
};

class StopRequest {
 public:
  /// Samples between two looks at the flag: at δ = 1e-5 s and the truth's substeps, a few
  /// milliseconds of work, so a stop is seen at once by a person and costs nothing measurable.
  static constexpr std::size_t kSamplesBetweenChecks = 4096;

  StopRequest() = default;  ///< never set
  explicit StopRequest(const std::atomic<bool>* flag) : flag_(flag) {}

  bool requested() const { return flag_ && flag_->load(std::memory_order_relaxed); }
  /// Throws RunStopped when the flag is set.
  void throw_if_requested() const {
    if (requested()) throw RunStopped();
  }
  /// throw_if_requested every kSamplesBetweenChecks samples (at k = 0, 4096, ...).
  void check_at_sample(std::size_t k) const {
    if (k % kSamplesBetweenChecks == 0) throw_if_requested();
  }

 private:
  const std::atomic<bool>* flag_ = nullptr;
};

}  // namespace stobench
