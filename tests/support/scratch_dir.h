#pragma once
// A fresh, empty directory for one test's files, under the system's temporary directory and named
// by the test binary's process id, so two test binaries run by ctest in parallel never share one.

#include <unistd.h>

#include <filesystem>
#include <string>

namespace stobench::testing {

inline std::filesystem::path scratch_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (prefix + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace stobench::testing
