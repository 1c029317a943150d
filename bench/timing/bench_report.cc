#include "bench/timing/bench_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <stdexcept>

#include "bench/io/json_reader.h"

namespace stobench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double nanoseconds_per_unit(const std::string& unit, const std::string& path) {
  if (unit == "ns") return 1.0;
  if (unit == "us") return 1e3;
  if (unit == "ms") return 1e6;
  if (unit == "s") return 1e9;
  throw JsonInputError(path, "expected time_unit ns, us, ms or s, got \"" + unit + "\"");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

struct Entry {
  std::string name, floor;
  int n = 1;
  std::vector<double> ns_per_step;
  int repetitions = 0;  ///< from the aggregate; 0: count the entries
};

const nlohmann::json& field(const nlohmann::json& entry, const char* key, const std::string& path) {
  if (!entry.contains(key)) throw JsonInputError(path, std::string("missing \"") + key + "\"");
  return entry.at(key);
}

std::string text(const nlohmann::json& entry, const char* key, const std::string& path) {
  const nlohmann::json& v = field(entry, key, path);
  if (!v.is_string()) throw JsonInputError(path + "." + key, "expected a string, got " + json_snippet(v));
  return v.get<std::string>();
}

std::string format(const char* spec, double v) {
  if (!std::isfinite(v)) return "—";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, v);
  return buffer;
}

}  // namespace

std::vector<BenchmarkRow> read_benchmark_rows(const nlohmann::json& doc, const std::string& path) {
  const nlohmann::json& benchmarks = field(doc, "benchmarks", path + ": $");
  if (!benchmarks.is_array()) throw JsonInputError(path + ": $.benchmarks", "expected an array");
  bool has_medians = false;
  for (const nlohmann::json& b : benchmarks) has_medians |= b.value("aggregate_name", "") == "median";
  std::vector<Entry> entries;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < benchmarks.size(); ++i) {
    const nlohmann::json& b = benchmarks[i];
    const std::string at = path + ": $.benchmarks[" + std::to_string(i) + "]";
    const bool aggregate = b.value("run_type", "iteration") == "aggregate";
    if (has_medians ? !(aggregate && b.value("aggregate_name", "") == "median") : aggregate) continue;
    if (b.contains("error_occurred") && b["error_occurred"].get<bool>()) {
      throw JsonInputError(at, "benchmark " + b.value("name", "?") + " failed: " + b.value("error_message", ""));
    }
    const std::string name = text(b, "run_name", at);
    const double steps = read_number(field(b, "steps", at), at + ".steps");
    if (!(steps > 0)) throw JsonInputError(at + ".steps", "expected a count > 0");
    const double ns = read_number(field(b, "cpu_time", at), at + ".cpu_time") *
                      nanoseconds_per_unit(text(b, "time_unit", at), at + ".time_unit") / steps;
    auto [it, inserted] = index.emplace(name, entries.size());
    if (inserted) {
      Entry e;
      e.name = name;
      const std::string label = b.value("label", "");
      if (label.rfind("floor=", 0) == 0) e.floor = label.substr(6);
      e.n = static_cast<int>(read_number(field(b, "n", at), at + ".n"));
      entries.push_back(e);
    }
    entries[it->second].ns_per_step.push_back(ns);
    // A median aggregate stands for the repetitions it was taken over.
    if (aggregate) entries[it->second].repetitions = static_cast<int>(b.value("repetitions", 1));
  }
  std::vector<BenchmarkRow> rows;
  for (const Entry& e : entries) {
    const int repetitions = e.repetitions > 0 ? e.repetitions : static_cast<int>(e.ns_per_step.size());
    rows.push_back({e.name, e.floor, e.n, median(e.ns_per_step), repetitions});
  }
  return rows;
}

std::vector<PerformanceTarget> evaluate_targets(const std::vector<BenchmarkRow>& rows) {
  std::map<std::string, const BenchmarkRow*> by_name;
  for (const BenchmarkRow& r : rows) by_name[r.name] = &r;
  const auto ns = [&](const std::string& name) { return by_name.count(name) ? by_name[name]->ns_per_step : kNaN; };
  const auto ratio = [&](const std::string& name) {
    return by_name.count(name) ? by_name[name]->ns_per_step / ns(by_name[name]->floor) : kNaN;
  };
  std::vector<PerformanceTarget> targets;
  for (const char* d : {"explicit_euler", "semi_implicit", "implicit"}) {
    const std::string disc(d);
    targets.push_back(
        {"STO step, n = 1 (paper's model), " + disc + ", / floor", ratio("StepCost/sto_paper_" + disc + "_n1"), 1.5});
  }
  for (const char* d : {"explicit_euler", "semi_implicit", "implicit"}) {
    const std::string disc(d);
    targets.push_back({"STO cost per coordinate at n = 12 / at n = 1, " + disc,
                       ns("StepCost/sto_" + disc + "_n12") / 12.0 / ns("StepCost/sto_" + disc + "_n1"), 0.4});
  }
  // The baselines against their floors: Luenberger and high-gain within 1.5×, the EKF within
  // 1.2× of the scalar 2-state filter (at n = 1: for n > 1 the filter's covariance is a full
  // 2n × 2n matrix, the floor n scalar filters, a different algorithm, reported but not a target).
  for (const char* name : {"luenberger", "high_gain"}) {
    const std::string b(name);
    targets.push_back({b + " step, n = 1 (paper's model), / floor", ratio("StepCost/" + b + "_paper_n1"), 1.5});
    for (const char* n : {"1", "2", "6", "12"}) {
      targets.push_back({b + " step, n = " + n + ", / floor", ratio("StepCost/" + b + "_n" + n), 1.5});
    }
  }
  targets.push_back({"ekf step, n = 1 (paper's model), / scalar floor", ratio("StepCost/ekf_paper_n1"), 1.2});
  targets.push_back({"ekf step, n = 1, / scalar floor", ratio("StepCost/ekf_n1"), 1.2});
  for (const char* d : {"explicit_euler", "semi_implicit", "implicit"}) {
    const std::string disc(d);
    targets.push_back({"STO run (truth + sampling + observer), " + disc + ", / floor loop with the same plant",
                       ratio("Simulation/sto_" + disc), 3.0});
  }
  return targets;
}

std::string render_benchmark_report(const nlohmann::json& doc, const std::string& path) {
  const std::vector<BenchmarkRow> rows = read_benchmark_rows(doc, path);
  std::map<std::string, double> ns_by_name;
  for (const BenchmarkRow& r : rows) ns_by_name[r.name] = r.ns_per_step;
  const nlohmann::json context = doc.value("context", nlohmann::json::object());
  const auto context_text = [&](const char* key) {
    if (!context.contains(key)) return std::string("unknown");
    return context[key].is_string() ? context[key].get<std::string>() : context[key].dump();
  };
  int repetitions = 0;
  for (const BenchmarkRow& r : rows) repetitions = std::max(repetitions, r.repetitions);

  std::string out = "# Step cost and simulation throughput\n\n";
  out += "Generated by `stobench bench-report` from `" + path + "` (Google Benchmark, CPU time).\n\n";
  out += "- commit `" + context_text("stobench_git_commit") + "`, " + context_text("stobench_compiler") + ", flags `" +
         context_text("stobench_flags") + "`\n";
  out += "- " + context_text("cpu_model") + ", " + context_text("num_cpus") + " CPUs at " +
         context_text("mhz_per_cpu") + " MHz, load average " + context_text("load_avg") + ", " + context_text("date") +
         "\n";
  out += "- each time is the median of " + std::to_string(repetitions) +
         " repetitions; a ratio divides two medians of the same run\n\n";
  out += "| benchmark | n | ns/step | steps/s | floor | floor ns/step | ratio |\n";
  out += "|---|---:|---:|---:|---|---:|---:|\n";
  for (const BenchmarkRow& r : rows) {
    const bool has_floor = !r.floor.empty() && ns_by_name.count(r.floor);
    const double floor_ns = has_floor ? ns_by_name[r.floor] : kNaN;
    out += "| " + r.name + " | " + std::to_string(r.n) + " | " + format("%.2f", r.ns_per_step) + " | " +
           format("%.3g", 1e9 / r.ns_per_step) + " | " + (r.floor.empty() ? "—" : r.floor) + " | " +
           format("%.2f", floor_ns) + " | " + format("%.2f", r.ns_per_step / floor_ns) + " |\n";
  }
  out += "\n## Targets\n\n| target | value | limit | met |\n|---|---:|---:|---|\n";
  for (const PerformanceTarget& t : evaluate_targets(rows)) {
    const std::string met = std::isfinite(t.value) ? (t.value <= t.limit ? "yes" : "**no**") : "not measured";
    out +=
        "| " + t.description + " | " + format("%.2f", t.value) + " | " + format("%.2f", t.limit) + " | " + met + " |\n";
  }
  return out;
}

}  // namespace stobench
