#include "bench/study/study_runner.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "bench/io/json_reader.h"
#include "bench/io/progress_bar.h"
#include "bench/io/provenance.h"
#include "bench/study/case_spec.h"
#include "bench/study/result_table.h"

namespace stobench {
namespace fs = std::filesystem;
namespace {

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

std::string cell_file(const fs::path& dir, int g, int r) {
  char name[64];
  std::snprintf(name, sizeof name, "g%d_r%d.json", g, r);
  return (dir / "cells" / name).string();
}

/// The study directory holds this scenario, or is new (then the scenario is written).
void claim_study_dir(const fs::path& dir, const Scenario& s) {
  const std::string path = (dir / "scenario.json").string();
  if (fs::exists(path)) {
    if (read_json_file(path) != s.source) {
      throw std::invalid_argument(dir.string() + " holds the results of a different version of study \"" + s.name +
                                  "\"; choose another --out, or delete that directory to start over");
    }
    return;
  }
  write_file_atomically(path, s.source.dump(2) + "\n");
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  Shard shard;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    std::size_t used = 0;
    shard.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("");
    const std::string count = text.substr(slash + 1);
    shard.count = std::stoi(count, &used);
    if (used != count.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard expects i/N with whole numbers 0 <= i < N, e.g. 0/4, got \"" + text + "\"");
  }
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count) {
    throw std::invalid_argument("--shard expects i/N with 0 <= i < N, got \"" + text + "\"");
  }
  return shard;
}

std::vector<CellResult> read_cells(const std::string& study_dir) {
  std::vector<CellResult> cells;
  const fs::path dir = fs::path(study_dir) / "cells";
  if (!fs::exists(dir)) return cells;
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".json") files.push_back(e.path());  // *.tmp.* files are unfinished writes
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) cells.push_back(cell_from_json(read_json_file(f.string()), f.string() + ": $"));
  return cells;
}

StudyOutcome run_study(const Scenario& s, const StudyOptions& options) {
  const fs::path dir = fs::path(options.out_dir) / s.name;
  claim_study_dir(dir, s);
  const std::string started = utc_now();

  struct Task {
    int grid, replicate;
  };
  std::vector<Task> tasks;
  StudyOutcome outcome;
  outcome.study_dir = dir.string();
  const long total = static_cast<long>(s.grid.size()) * s.seed_count;
  for (long i = options.shard.index; i < total; i += options.shard.count) {
    const Task t{static_cast<int>(i / s.seed_count), static_cast<int>(i % s.seed_count)};
    ++outcome.cells_in_shard;
    if (fs::exists(cell_file(dir, t.grid, t.replicate))) {
      ++outcome.cells_resumed;
    } else {
      tasks.push_back(t);
    }
  }
  std::vector<CaseSpec> cases;
  for (const GridPoint& p : s.grid) cases.push_back(parse_case(p.scenario, s.name + ": $"));

  const int threads =
      std::max(1, std::min<int>(options.threads > 0 ? options.threads : std::thread::hardware_concurrency(),
                                static_cast<int>(std::max<std::size_t>(tasks.size(), 1))));
  ProgressBar progress(s.name, static_cast<long>(tasks.size()), options.progress);
  std::atomic<std::size_t> next{0};
  std::atomic<long> finished{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  // The replicates of a grid point share its truth when the seed does not change it; each worker
  // keeps its buffers from cell to cell (bench/study/cell_workspace.h).
  TruthCache truth_cache(static_cast<std::size_t>(threads) + 1);
  const auto worker = [&] {
    CellWorkspace workspace;
    for (;;) {
      if (failed.load() || (options.stop && options.stop->load())) return;
      const std::size_t i = next.fetch_add(1);
      if (i >= tasks.size()) return;
      const Task t = tasks[i];
      try {
        const CellResult cell = run_cell(cases[t.grid], t.grid, t.replicate, replicate_seed(s.base_seed, t.replicate),
                                         &truth_cache, &workspace);
        write_file_atomically(cell_file(dir, t.grid, t.replicate), to_json(cell).dump() + "\n");
        ++finished;
        progress.advance();
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  progress.finish();
  if (first_error) std::rethrow_exception(first_error);
  outcome.cells_run = finished.load();
  outcome.interrupted = outcome.cells_resumed + outcome.cells_run < outcome.cells_in_shard;

  std::vector<CellResult> cells = read_cells(dir.string());
  if (static_cast<long>(cells.size()) == total) {
    const nlohmann::json run_info = {
        {"started", started},
        {"finished", utc_now()},
        {"threads", threads},
        {"shard", std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count)}};
    outcome.table_path = (dir / "table.json").string();
    write_file_atomically(outcome.table_path, build_table(s, cells, run_info).dump(2) + "\n");
  }
  return outcome;
}

void merge_studies(const std::vector<std::string>& study_dirs, const std::string& out_path) {
  if (study_dirs.empty()) throw std::invalid_argument("merge: name at least one shard directory");
  const std::string started = utc_now();
  nlohmann::json source;
  std::vector<CellResult> cells;
  for (const std::string& d : study_dirs) {
    const std::string scenario_path = (fs::path(d) / "scenario.json").string();
    if (!fs::exists(scenario_path)) {
      throw std::invalid_argument(
          d + ": not a study directory (no scenario.json); give the OUT/NAME directories of the shards");
    }
    const nlohmann::json this_source = read_json_file(scenario_path);
    if (source.is_null()) source = this_source;
    if (this_source != source)
      throw std::invalid_argument(d + ": holds a different scenario than " + study_dirs.front());
    for (CellResult& c : read_cells(d)) cells.push_back(std::move(c));
  }
  const Scenario s = parse_scenario(source, study_dirs.front() + "/scenario.json");
  std::sort(cells.begin(), cells.end(), [](const CellResult& a, const CellResult& b) {
    return std::tie(a.grid_index, a.replicate) < std::tie(b.grid_index, b.replicate);
  });
  cells.erase(std::unique(cells.begin(), cells.end(),
                          [](const CellResult& a, const CellResult& b) {
                            return a.grid_index == b.grid_index && a.replicate == b.replicate;
                          }),
              cells.end());
  const nlohmann::json run_info = {{"merged_from", study_dirs}, {"started", started}, {"finished", utc_now()}};
  write_file_atomically(out_path, build_table(s, cells, run_info).dump(2) + "\n");
}

}  // namespace stobench
