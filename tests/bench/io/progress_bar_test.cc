// Progress in a log is plain lines, one per tenth of the work; on a terminal it is a bar redrawn
// in place.

#include "bench/io/progress_bar.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace stobench {
namespace {

/// What a ProgressBar of this style writes for `total` units, all done.
std::string written(ProgressStyle style, long total) {
  std::FILE* file = std::tmpfile();
  {
    ProgressBar progress("study", total, style, file);
    for (long i = 0; i < total; ++i) progress.advance();
    progress.finish();
  }
  std::string text(static_cast<std::size_t>(std::ftell(file)), '\0');
  std::rewind(file);
  text.resize(std::fread(text.data(), 1, text.size(), file));
  std::fclose(file);
  return text;
}

long count_of(const std::string& text, char c) { return static_cast<long>(std::count(text.begin(), text.end(), c)); }

TEST(ProgressBar, LinesComeOnePerTenthWithoutCarriageReturns) {
  const std::string text = written(ProgressStyle::kLines, 40);
  EXPECT_EQ(count_of(text, '\n'), 10) << text;
  EXPECT_EQ(count_of(text, '\r'), 0) << text;
  EXPECT_EQ(text.rfind("study: 4/40 (10 %), ", 0), 0u) << text;
  EXPECT_NE(text.find("\nstudy: 40/40 (100 %), "), std::string::npos) << text;
}

TEST(ProgressBar, FewerUnitsThanTenthsGiveALinePerUnit) {
  const std::string text = written(ProgressStyle::kLines, 3);
  EXPECT_EQ(count_of(text, '\n'), 3) << text;
  EXPECT_NE(text.find("study: 1/3 (33 %), "), std::string::npos) << text;
}

TEST(ProgressBar, TheBarRedrawsInPlaceAndEndsItsLine) {
  const std::string text = written(ProgressStyle::kBar, 40);
  EXPECT_GE(count_of(text, '\r'), 2) << text;  // the first unit and the final state at least
  EXPECT_EQ(count_of(text, '\n'), 1) << text;
  EXPECT_NE(text.find("40/40"), std::string::npos) << text;
}

TEST(ProgressBar, NoneWritesNothing) { EXPECT_EQ(written(ProgressStyle::kNone, 40), ""); }

}  // namespace
}  // namespace stobench
