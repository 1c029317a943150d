#include "bench/study/merged_traces.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "bench/io/json_document.h"
#include "bench/io/provenance.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot read it");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

/// The finished traces of one study directory: its traces/g<G>_r<R>.csv that have their JSON beside
/// them (write_file_atomically's temporaries have other names), in name order.
std::vector<fs::path> finished_traces(const std::string& study_dir) {
  const fs::path dir = fs::path(study_dir) / "traces";
  std::vector<fs::path> traces;
  if (!fs::is_directory(dir)) return traces;
  const std::regex trace_name(R"(g[0-9]+_r[0-9]+\.csv)");
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const fs::path& csv = entry.path();
    if (entry.is_regular_file() && std::regex_match(csv.filename().string(), trace_name) &&
        fs::exists(fs::path(csv).replace_extension(".json"))) {
      traces.push_back(csv);
    }
  }
  std::sort(traces.begin(), traces.end());
  return traces;
}

}  // namespace

int gather_traces(const std::vector<std::string>& study_dirs, const Scenario& scenario, const std::string& traces_dir) {
  std::map<std::string, fs::path> gathered;  // a trace's file name -> the CSV it was copied from
  for (const std::string& d : study_dirs) {
    for (const fs::path& csv : finished_traces(d)) {
      const fs::path about = fs::path(csv).replace_extension(".json");
      const std::string fingerprint = read_json_file(about.string()).value("scenario_fingerprint", "");
      if (fingerprint != scenario.fingerprint) {
        throw std::invalid_argument(about.string() + ": a trace of another version of study " + scenario.name +
                                    " (scenario fingerprint \"" + fingerprint + "\", the study's \"" +
                                    scenario.fingerprint +
                                    "\"); delete it and its CSV, or trace the cell again with run --traces");
      }
      const std::string name = csv.filename().string();
      const std::string bytes = file_bytes(csv);
      if (const auto earlier = gathered.find(name); earlier != gathered.end()) {
        if (file_bytes(earlier->second) != bytes) {
          throw std::invalid_argument("merge: " + earlier->second.string() + " and " + csv.string() +
                                      " are two different traces of one cell; delete one of them and run "
                                      "its shard again, which traces the cell anew");
        }
        continue;
      }
      write_file_atomically((fs::path(traces_dir) / name).string(), bytes);
      write_file_atomically((fs::path(traces_dir) / about.filename()).string(), file_bytes(about));
      gathered.emplace(name, csv);
    }
  }
  return static_cast<int>(gathered.size());
}

}  // namespace stobench
