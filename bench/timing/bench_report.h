#pragma once
// The Markdown rendering of a stobench_benchmarks JSON file (--benchmark_out): ns per step of
// every row, the ratio to the floor its label names, measured in the same run, and the issue's
// performance targets checked on those ratios.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace stobench {

/// One benchmark's timing: the median over repetitions when the file has them.
struct BenchmarkRow {
  std::string name;          ///< e.g. "StepCost/sto_explicit_euler_n1"
  std::string floor;         ///< the name of the row it is compared with; empty for a floor
  int n = 1;                 ///< coordinates
  double ns_per_step = 0.0;  ///< CPU time per estimator (or simulation) step
  int repetitions = 1;       ///< how many measurements the median is taken over
};

/// The rows of a Google Benchmark JSON document (path names it in errors), in file order. Uses
/// the "median" aggregates when present, else the median of the repeated iteration entries.
std::vector<BenchmarkRow> read_benchmark_rows(const nlohmann::json& doc, const std::string& path);

/// One of the targets, evaluated on the rows (value is NaN when a row is missing).
struct PerformanceTarget {
  std::string description;
  double value = 0.0;
  double limit = 0.0;  ///< met when value <= limit
};

std::vector<PerformanceTarget> evaluate_targets(const std::vector<BenchmarkRow>& rows);

/// The whole report: context (commit, CPU, load), the table, the targets.
std::string render_benchmark_report(const nlohmann::json& doc, const std::string& path);

}  // namespace stobench
