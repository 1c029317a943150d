#include "identification/fit_progress.h"

#include <cstdio>
#include <utility>

namespace stobench {

FitProgressLines::FitProgressLines(std::FILE* out, double interval_seconds, Clock clock)
    : out_(out), interval_(interval_seconds), clock_(std::move(clock)) {
  if (!clock_) {
    clock_ = [start = std::chrono::steady_clock::now()] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
  }
}

std::string FitProgressLines::line(const FitProgress& p, double elapsed) {
  char time[32];
  std::snprintf(time, sizeof time, "%.1f", elapsed);
  std::string s = "stobench identify: progress: " + std::string(time) + " s elapsed; joint " + std::to_string(p.joint) +
                  ", " + p.law + ", " + p.stage;
  if (p.iteration >= 0) s += ", iteration " + std::to_string(p.iteration);
  return s + "; " + std::to_string(p.samples) + " samples";
}

void FitProgressLines::operator()(const FitProgress& progress) {
  const double now = clock_();
  if (now - last_ < interval_) return;
  last_ = now;
  ++lines_;
  std::fprintf(out_, "%s\n", line(progress, now).c_str());
  std::fflush(out_);
}

}  // namespace stobench
