#include "bench/io/provenance.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>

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

void write_file_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw std::runtime_error("cannot create directory " + target.parent_path().string() + ": " + ec.message());
  }
  const fs::path temporary = target.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + temporary.string() + ": " + std::strerror(errno));
    out << text;
    out.flush();
    if (!out) {
      out.close();
      fs::remove(temporary, ec);
      throw std::runtime_error("writing " + temporary.string() + " failed (disk full?)");
    }
  }
  fs::rename(temporary, target, ec);
  if (ec) {
    fs::remove(temporary, ec);
    throw std::runtime_error("cannot move " + temporary.string() + " to " + path + ": " + ec.message());
  }
}

}  // namespace stobench
