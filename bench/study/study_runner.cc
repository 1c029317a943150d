#include "bench/study/study_runner.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "bench/io/directory_lock.h"
#include "bench/io/json_document.h"
#include "bench/io/json_reader.h"
#include "bench/io/progress_bar.h"
#include "bench/io/provenance.h"
#include "bench/io/trace_csv.h"
#include "bench/study/case_spec.h"
#include "bench/study/cell_files.h"
#include "bench/study/merged_traces.h"
#include "bench/study/result_table.h"
#include "bench/study/study_limits.h"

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

/// The scenario as scenario.json records it: the source with its fingerprint.
nlohmann::json recorded_scenario(const Scenario& s) {
  nlohmann::json recorded = s.source;
  recorded["fingerprint"] = s.fingerprint;
  return recorded;
}

/// The study directory holds this scenario, or is new (then the scenario is written, once the
/// cells already there, if any, are found to be its). Clears the temporaries that killed runs
/// left there.
void claim_study_dir(const fs::path& dir, const Scenario& s) {
  remove_stale_temporaries(dir.string());
  remove_stale_temporaries((dir / "cells").string());
  remove_stale_temporaries((dir / "traces").string());
  const std::string path = (dir / "scenario.json").string();
  if (fs::exists(path)) {
    if (read_json_file(path) != recorded_scenario(s)) {
      throw std::invalid_argument(dir.string() + " holds the results of a different version of study \"" + s.name +
                                  "\"; choose another --out, or delete that directory to start over");
    }
    return;
  }
  read_cells(dir.string(), s);
  write_file_atomically(path, recorded_scenario(s).dump(2) + "\n");
}

/// Refuses an output path inside one of the directories merged, so a merge never overwrites a
/// shard's files.
void check_outside_shards(const std::string& out_path, const std::vector<std::string>& study_dirs) {
  const fs::path out = fs::weakly_canonical(fs::absolute(out_path));
  for (const std::string& d : study_dirs) {
    fs::path shard = fs::weakly_canonical(fs::absolute(d));
    if (!shard.has_filename()) shard = shard.parent_path();  // "DIR/" names DIR
    const auto [shard_end, out_end] = std::mismatch(shard.begin(), shard.end(), out.begin(), out.end());
    if (shard_end == shard.end()) {
      throw std::invalid_argument("merge: --out " + out_path + " is inside shard directory " + d +
                                  "; write the table outside the shards");
    }
  }
}

/// The trace of a traced cell (bench/io/trace_csv.h) and, beside it, what it is and where it came from.
void write_trace(const fs::path& dir, const Scenario& s, const CellResult& cell, const CellTrace& trace) {
  std::vector<TraceColumn> columns;
  for (std::size_t i = 0; i < trace.names.size(); ++i) columns.push_back({trace.names[i], trace.columns[i]});
  const std::string csv = trace_file(dir.string(), cell.grid_index, cell.replicate);
  write_file_atomically(csv, columns_csv(columns));
  nlohmann::json parameters = nlohmann::json::object();
  for (const auto& [path, value] : s.grid[static_cast<std::size_t>(cell.grid_index)].overrides)
    parameters[path] = value;
  const nlohmann::json about = {{"schema", kTraceSchema},
                                {"study", s.name},
                                {"scenario_fingerprint", s.fingerprint},
                                {"grid_index", cell.grid_index},
                                {"replicate", cell.replicate},
                                {"seed", cell.seed},
                                {"parameters", parameters},
                                {"stride", trace.stride},
                                {"estimators", s.estimator_labels},
                                {"columns", trace.names},
                                {"provenance", provenance_json()}};
  write_file_atomically(fs::path(csv).replace_extension(".json").string(), about.dump(2) + "\n");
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

StudyOutcome run_study(const Scenario& s, const StudyOptions& options) {
  const fs::path dir = fs::path(options.out_dir) / s.name;
  const DirectoryLock lock(dir.string());
  claim_study_dir(dir, s);
  const std::string started = utc_now();

  struct Cell {
    int grid, replicate;
  };
  std::vector<Cell> pending;
  StudyOutcome outcome;
  outcome.study_dir = dir.string();
  const long total = static_cast<long>(s.grid.size()) * s.seed_count;
  std::vector<bool> on_disk(static_cast<std::size_t>(total), false);
  for (const CellOnDisk& c : read_cells(dir.string(), s)) {
    // A traced cell without its trace is run again: its cell comes out the same, its trace is written.
    const bool untraced = s.traces.contains({c.cell.grid_index, c.cell.replicate}) &&
                          !fs::exists(trace_file(dir.string(), c.cell.grid_index, c.cell.replicate));
    on_disk[static_cast<std::size_t>(c.cell.grid_index) * s.seed_count + c.cell.replicate] = !untraced;
  }
  for (long i = options.shard.index; i < total; i += options.shard.count) {
    ++outcome.cells_in_shard;
    if (on_disk[static_cast<std::size_t>(i)]) {
      ++outcome.cells_resumed;
    } else {
      pending.push_back({static_cast<int>(i / s.seed_count), static_cast<int>(i % s.seed_count)});
    }
  }

  std::vector<CaseSpec> cases;
  for (const GridPoint& p : s.grid) cases.push_back(parse_case(p.scenario, s.name + ": $"));
  const int threads =
      std::max(1, std::min<int>(options.threads > 0 ? options.threads : std::thread::hardware_concurrency(),
                                static_cast<int>(std::max<std::size_t>(pending.size(), 1))));
  // A task is up to replicates_per_task untraced replicates of one grid point whose replicates
  // step together (replicates_step_together), fewer when that would leave a thread without work;
  // any other cell is a task of its own, written as soon as it is done.
  const std::size_t cells_per_thread = (pending.size() + threads - 1) / threads;
  const std::size_t per_task =
      std::clamp<std::size_t>(cells_per_thread, 1, static_cast<std::size_t>(std::max(1, options.replicates_per_task)));
  const auto alone = [&](const Cell& c) {
    return s.traces.contains({c.grid, c.replicate}) || !replicates_step_together(cases[c.grid]);
  };
  std::vector<std::vector<Cell>> tasks;
  for (const Cell& c : pending) {
    if (alone(c) || tasks.empty() || alone(tasks.back().front()) || tasks.back().size() >= per_task ||
        tasks.back().front().grid != c.grid) {
      tasks.emplace_back();
    }
    tasks.back().push_back(c);
  }
  check_memory(s, cases, threads, static_cast<int>(per_task));
  ProgressBar progress(s.name, static_cast<long>(pending.size()), options.progress);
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
      const std::vector<Cell>& task = tasks[i];
      const int grid = task.front().grid;
      try {
        const auto save = [&](CellResult& cell) {
          cell.fingerprint = s.fingerprint;
          write_file_atomically(cell_file(dir.string(), grid, cell.replicate), to_json(cell).dump() + "\n");
          ++finished;
          progress.advance();
        };
        const int first = task.front().replicate;
        if (s.traces.contains({grid, first})) {
          CellTrace trace;
          trace.stride = s.traces.stride;
          CellResult cell = run_cell(cases[grid], grid, first, replicate_seed(s.base_seed, first), &truth_cache,
                                     &workspace, &trace, StopRequest(options.stop));
          // The trace first: a cell on disk has its trace, unless it was traced only after it ran.
          write_trace(dir, s, cell, trace);
          save(cell);
          continue;
        }
        std::vector<ReplicateSeed> replicates;
        for (const Cell& c : task) replicates.push_back({c.replicate, replicate_seed(s.base_seed, c.replicate)});
        for (CellResult& cell :
             run_replicates(cases[grid], grid, replicates, &truth_cache, &workspace, StopRequest(options.stop))) {
          save(cell);
        }
      } catch (const RunStopped&) {
        return;  // the cell in progress is dropped; the finished ones are on disk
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

  const std::vector<CellResult> cells = join_cells(read_cells(dir.string(), s));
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

int merge_studies(const std::vector<std::string>& study_dirs, const std::string& out_path) {
  if (study_dirs.empty()) throw std::invalid_argument("merge: name at least one shard directory");
  const std::string started = utc_now();
  nlohmann::json source;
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
  }
  check_outside_shards(out_path, study_dirs);
  const Scenario s = parse_scenario(source, study_dirs.front() + "/scenario.json");
  std::vector<CellOnDisk> found;
  for (const std::string& d : study_dirs) {
    for (CellOnDisk& c : read_cells(d, s)) found.push_back(std::move(c));
  }
  const std::vector<CellResult> cells = join_cells(std::move(found));
  // The traces first: a merged table has its traces beside it.
  const int traces = gather_traces(study_dirs, s, (fs::path(out_path).parent_path() / "traces").string());
  const nlohmann::json run_info = {{"merged_from", study_dirs}, {"started", started}, {"finished", utc_now()}};
  write_file_atomically(out_path, build_table(s, cells, run_info).dump(2) + "\n");
  return traces;
}

}  // namespace stobench
