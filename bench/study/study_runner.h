#pragma once
// Running a study: the grid × seeds cells in parallel, each written atomically to its own file as
// it finishes, so an interrupted or killed study resumes where it stopped, and shards of one study
// run on different machines join into the table a single machine would have written.
//
// Layout of the output directory OUT/NAME/:
//   scenario.json      the scenario as given, with its fingerprint (a rerun into the same
//                      directory must match it)
//   cells/g<G>_r<R>.json  one finished cell (grid point G, replicate R), with the fingerprint
//   traces/g<G>_r<R>.csv  the time series of a traced cell (Scenario::traces), every stride-th sample,
//                      and g<G>_r<R>.json beside it: its study, cell, seed, stride, columns, provenance
//   table.json         the results table, once every cell is there
//   .lock              held by the run writing the directory (bench/io/directory_lock.h): a
//                      second run on it is refused with the holder's pid, not mixed in

#include <atomic>
#include <string>
#include <vector>

#include "bench/io/progress_bar.h"
#include "bench/study/cell_runner.h"
#include "bench/study/scenario.h"

namespace stobench {

inline constexpr const char* kTraceSchema = "stobench/trace/v1";

/// Shard i of N (0 <= i < N): the cells whose index modulo N is i.
struct Shard {
  int index = 0;
  int count = 1;
};

/// Parses "i/N"; throws std::invalid_argument with the expected form.
Shard parse_shard(const std::string& text);

struct StudyOptions {
  std::string out_dir = "results";
  int threads = 0;  ///< 0: every hardware thread
  Shard shard{};
  ProgressStyle progress = ProgressStyle::kNone;  ///< how the cells done show on standard error
  /// At most this many replicates of a grid point run together (run_replicates, bench/study/cell_runner.h),
  /// fewer when there are few cells per thread; 1 runs every cell alone. The results are the same.
  int replicates_per_task = kReplicateLanes;
  const std::atomic<bool>* stop =
      nullptr;  ///< set (e.g. by SIGINT): the running cells stop within StopRequest::kSamplesBetweenChecks samples and
                ///< are dropped, the finished ones kept
};

struct StudyOutcome {
  std::string study_dir;
  long cells_in_shard = 0;
  long cells_resumed = 0;  ///< found finished on disk and not rerun
  long cells_run = 0;
  bool interrupted = false;
  std::string table_path;  ///< empty unless every cell of the study is on disk
};

StudyOutcome run_study(const Scenario& scenario, const StudyOptions& options);

/// Joins shard directories of one study into a table at out_path (errors if they are of different
/// studies or cells are missing), with the shards' traces in traces/ beside it (bench/study/merged_traces.h);
/// returns the number of traced cells gathered.
int merge_studies(const std::vector<std::string>& study_dirs, const std::string& out_path);

}  // namespace stobench
