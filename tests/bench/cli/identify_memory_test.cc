// The memory of `stobench identify` on a long log: the kernel's peak resident set of the child
// (wait4's rusage) grows with the logged samples by at most kBytesPerSample, the bound that
// docs/identification.md states for the Coulomb–viscous law. Two logs of the paper's pendulum,
// 5 s and 20 s at 1 ms: the difference of their peaks over the difference of their samples is the
// cost of a sample, without the fixed part (the binary, its libraries, the smaller buffers).
// Measured: about 400 bytes per sample; a buffer of 16 doubles per sample more (the fit trace of
// every sample, a copy of a Jacobian) would exceed the bound.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/run_command.h"
#include "tests/support/scratch_dir.h"

extern char** environ;

namespace stobench {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

/// docs/identification.md: the peak grows by at most this per sample of the log (Coulomb–viscous).
constexpr double kBytesPerSample = 500.0;

/// The peak resident set [bytes] of `stobench ARGS...` (its output discarded); fails the test
/// unless it exits 0.
double peak_resident_bytes(const std::vector<std::string>& args) {
  std::vector<std::string> argv_strings = {STOBENCH_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(spawned, 0) << STOBENCH_BINARY;
  if (spawned != 0) return 0.0;
  int status = 0;
  rusage usage{};
  EXPECT_EQ(wait4(pid, &status, 0, &usage), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "stobench " << args.front() << " failed";
  return 1024.0 * static_cast<double>(usage.ru_maxrss);  // ru_maxrss is in KiB on Linux
}

TEST(IdentifyMemory, ThePeakGrowsByAtMostKBytesPerSampleOfTheLog) {
  if (kAddressSanitizer) {
    GTEST_SKIP() << "AddressSanitizer keeps freed memory resident (its quarantine) and pads every allocation: the "
                    "peak is not the fit's";
  }
  const std::filesystem::path dir = stobench::testing::scratch_dir("stobench_identify_memory", "logs");
  double peak[2] = {0.0, 0.0};
  const double seconds[2] = {5.0, 20.0};
  for (int i = 0; i < 2; ++i) {
    const std::string log = (dir / ("log" + std::to_string(i) + ".csv")).string();
    const testing::CommandResult simulated =
        testing::run_command(testing::shell_quote(STOBENCH_BINARY) + " simulate-log pendulum --noise 1e-4 --duration " +
                             std::to_string(seconds[i]) + " --out " + testing::shell_quote(log));
    ASSERT_EQ(simulated.exit_code, 0) << simulated.output;
    peak[i] = peak_resident_bytes({"identify", log, "--gravity", "--inertia", "0.1", "--no-law-comparison", "--out",
                                   (dir / ("id" + std::to_string(i) + ".json")).string()});
  }
  const double samples = 1000.0 * (seconds[1] - seconds[0]);  // 1 ms sampling
  const double per_sample = (peak[1] - peak[0]) / samples;
  std::printf("peak resident set: %.1f MB (5 s), %.1f MB (20 s): %.0f bytes per sample\n", peak[0] / 1e6, peak[1] / 1e6,
              per_sample);
  EXPECT_LE(per_sample, kBytesPerSample);
  EXPECT_GT(per_sample, 0.0);  // the measure sees the log at all
}

}  // namespace
}  // namespace stobench
