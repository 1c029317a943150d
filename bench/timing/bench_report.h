#pragma once
// The Markdown report of scripts/bench.sh (`stobench bench-report`): from a stobench_benchmarks
// JSON file (--benchmark_out, every repetition kept), the CPU time per step of every row and its
// ratio to the floor its label names; from the timed study and the long-log identification that
// bench.sh writes beside it, their wall time and memory; and the performance targets checked on
// all of them.
//
// A ratio is formed per repetition: repetition r of a row divided by repetition r of its floor,
// both from the same interleaved run (--benchmark_enable_random_interleaving, which runs the
// repetitions of every benchmark in one shuffled order, so the r-th repetitions of two rows fall
// in the same part of the run), and the report gives the median of those ratios and their range.

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace stobench {

/// One benchmark's timings, one per repetition.
struct BenchmarkRow {
  std::string name;  ///< e.g. "StepCost/sto_explicit_euler_n1"
  /// The rows whose sum it is compared with (its label "floor=A" or "floor=A+B+..."); empty for a floor.
  std::vector<std::string> floor;
  int n = 1;  ///< coordinates
  /// CPU time per estimator (or simulated) step, or per logged sample, by Google Benchmark's repetition_index.
  std::map<int, double> ns_per_repetition;
};

/// The rows of a Google Benchmark JSON document (path names it in errors), in file order, from
/// its iteration entries (the aggregates are ignored; a file of aggregates only is an error).
std::vector<BenchmarkRow> read_benchmark_rows(const nlohmann::json& doc, const std::string& path);

/// The median and range of some measurements (NaN, count 0, when there are none).
struct Spread {
  double median = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  int count = 0;
};

Spread spread_of(std::vector<double> values);

/// The sum of the rows' times, for each repetition index present in every row.
std::map<int, double> summed_by_repetition(const std::vector<const BenchmarkRow*>& rows);

/// numerator / (the sum of denominators) × scale, one ratio per repetition index present in every
/// row, in the order of the indices.
std::vector<double> paired_ratios(const BenchmarkRow& numerator, const std::vector<const BenchmarkRow*>& denominators,
                                  double scale = 1.0);

/// One target, evaluated: met when value.median <= limit.
struct PerformanceTarget {
  std::string description;
  Spread value;
  double limit = std::numeric_limits<double>::quiet_NaN();  ///< NaN: reported, no target
  std::string unit;                                         ///< "" for a ratio
  std::string conditions;      ///< how it was measured, where the report's header does not say (load, CPU time)
  std::string not_measured;    ///< why there is no value (empty when measured)
  bool missing_input = false;  ///< not measured because an input lacks what the target needs
};

/// What bench.sh measured: the benchmark file, and the timed study and long-log identification
/// (optional: their targets are then not measured).
struct BenchReportInputs {
  nlohmann::json benchmarks;
  std::string benchmarks_path;
  std::optional<nlohmann::json> study;  ///< scripts/bench.sh's monte_carlo_throughput.json
  std::string study_path;
  std::optional<nlohmann::json> long_log;  ///< scripts/bench.sh's long_log_identification.json
  std::string long_log_path;
};

std::vector<PerformanceTarget> evaluate_targets(const BenchReportInputs& inputs);

/// The whole report: context (commit, CPU, load), the table, the targets. With require_every_target,
/// a target whose benchmark or input file is missing is an error naming it (scripts/bench.sh: a
/// renamed benchmark must not silently leave the published report).
std::string render_benchmark_report(const BenchReportInputs& inputs, bool require_every_target = false);

}  // namespace stobench
