#include "bench/io/provenance.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>

namespace stobench {

namespace {

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

}  // namespace

nlohmann::json provenance_json() {
  utsname name{};
  nlohmann::json machine = {{"cpu", cpu_model()}, {"hardware_threads", std::thread::hardware_concurrency()}};
  if (uname(&name) == 0) {
    machine["os"] = std::string(name.sysname) + " " + name.release;
    machine["arch"] = name.machine;
  }
  return {{"schema_version", kResultsSchemaVersion},
          {"generator", "stobench"},
          {"git_commit", build_git_commit()},
          {"compiler", build_compiler()},
          {"flags", build_flags()},
          {"build_type", build_type()},
          {"machine", machine}};
}

namespace {

/// The temporaries of write_file_atomically are "<target>.tmp.<pid>.<n>": the pid tells a later
/// run whether the writer is dead and its leftover can go.
constexpr std::string_view kTemporaryMarker = ".tmp.";

/// A new temporary beside target, created exclusively (never an existing file, never through a
/// symlink): its descriptor and path.
std::pair<int, std::string> create_temporary(const std::filesystem::path& target) {
  static std::atomic<unsigned long> counter{0};
  for (int attempt = 0;; ++attempt) {
    const std::string path = target.string() + std::string(kTemporaryMarker) + std::to_string(::getpid()) + "." +
                             std::to_string(counter.fetch_add(1));
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return {fd, path};
    if (errno != EEXIST || attempt == 100) {
      throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
    }
  }
}

/// Writes all of text; the errno of the failure otherwise.
int write_all(int fd, const std::string& text) {
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

/// The pid of a temporary's writer, from its name (0 if the name is not a temporary's).
pid_t writer_of(const std::string& name) {
  const std::size_t marker = name.rfind(kTemporaryMarker);
  if (marker == std::string::npos) return 0;
  const char* digits = name.c_str() + marker + kTemporaryMarker.size();
  char* end = nullptr;
  const long pid = std::strtol(digits, &end, 10);
  return end != digits && *end == '.' && pid > 0 && pid <= std::numeric_limits<pid_t>::max() ? static_cast<pid_t>(pid)
                                                                                             : 0;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw std::runtime_error("cannot create directory " + target.parent_path().string() + ": " + ec.message());
  }
  const auto [fd, temporary] = create_temporary(target);
  int error = write_all(fd, text);
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    throw std::runtime_error("writing " + temporary + " failed (disk full?): " + std::strerror(error));
  }
  if (::rename(temporary.c_str(), path.c_str()) != 0) {
    error = errno;
    ::unlink(temporary.c_str());
    throw std::runtime_error("cannot move " + temporary + " to " + path + ": " + std::strerror(error));
  }
}

long remove_stale_temporaries(const std::string& dir) {
  namespace fs = std::filesystem;
  long removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const pid_t writer = writer_of(it->path().filename().string());
    if (writer == 0 || writer == ::getpid() || ::kill(writer, 0) == 0 || errno != ESRCH) continue;
    std::error_code ignored;
    removed += fs::remove(it->path(), ignored);
  }
  return removed;
}

}  // namespace stobench
