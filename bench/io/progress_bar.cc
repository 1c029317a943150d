#include "bench/io/progress_bar.h"

#include <unistd.h>

namespace stobench {

ProgressBar::ProgressBar(std::string label, long total, ProgressStyle style, std::FILE* out)
    : label_(std::move(label)), total_(total), style_(total > 0 ? style : ProgressStyle::kNone), out_(out) {}

ProgressStyle ProgressBar::style_for_stderr() {
  return ::isatty(STDERR_FILENO) == 1 ? ProgressStyle::kBar : ProgressStyle::kLines;
}

void ProgressBar::advance() {
  std::lock_guard<std::mutex> lock(mutex_);
  ++done_;
  if (style_ == ProgressStyle::kLines) {
    const int tenths = static_cast<int>(done_ * 10 / total_);
    if (tenths > tenths_written_) {
      tenths_written_ = tenths;
      write_line();
    }
    return;
  }
  if (style_ != ProgressStyle::kBar) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100) && done_ < total_) return;
  last_draw_ = now;
  draw_bar(false);
}

void ProgressBar::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (style_ == ProgressStyle::kBar) draw_bar(true);
}

void ProgressBar::draw_bar(bool final) {
  constexpr int kWidth = 30;
  const double fraction = static_cast<double>(done_) / static_cast<double>(total_);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = done_ > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  std::fprintf(out_, "\r%s [%s] %ld/%ld  %.0fs elapsed, ETA %.0fs ", label_.c_str(), bar.c_str(), done_, total_,
               elapsed, eta);
  if (final) std::fprintf(out_, "\n");
  std::fflush(out_);
}

void ProgressBar::write_line() {
  const double fraction = static_cast<double>(done_) / static_cast<double>(total_);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::fprintf(out_, "%s: %ld/%ld (%.0f %%), %.0f s elapsed, ETA %.0f s\n", label_.c_str(), done_, total_,
               100.0 * fraction, elapsed, elapsed * (1.0 - fraction) / fraction);
  std::fflush(out_);
}

}  // namespace stobench
