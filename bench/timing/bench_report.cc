#include "bench/timing/bench_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "bench/io/json_reader.h"

namespace stobench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The fewest repetitions a published ratio is the median of (docs/benchmarks.md).
constexpr int kMinRepetitions = 3;

double nanoseconds_per_unit(const std::string& unit, const std::string& path) {
  if (unit == "ns") return 1.0;
  if (unit == "us") return 1e3;
  if (unit == "ms") return 1e6;
  if (unit == "s") return 1e9;
  throw JsonInputError(path, "expected time_unit ns, us, ms or s, got \"" + unit + "\"");
}

const nlohmann::json& field(const nlohmann::json& entry, const char* key, const std::string& path) {
  if (!entry.contains(key)) throw JsonInputError(path, std::string("missing \"") + key + "\"");
  return entry.at(key);
}

std::string text(const nlohmann::json& entry, const char* key, const std::string& path) {
  const nlohmann::json& v = field(entry, key, path);
  if (!v.is_string()) throw JsonInputError(path + "." + key, "expected a string, got " + json_snippet(v));
  return v.get<std::string>();
}

/// "floor=A+B+...": the rows a benchmark is compared with (their sum).
std::vector<std::string> floor_of(const std::string& label, const std::string& path) {
  std::vector<std::string> rows;
  if (label.rfind("floor=", 0) != 0) return rows;
  const std::string list = label.substr(6);
  for (std::size_t begin = 0;;) {
    const std::size_t end = list.find('+', begin);
    const std::string name = list.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    if (name.empty()) throw JsonInputError(path, "the label \"" + label + "\" names an empty floor row");
    rows.push_back(name);
    if (end == std::string::npos) return rows;
    begin = end + 1;
  }
}

std::string format(const char* spec, double v) {
  if (!std::isfinite(v)) return "—";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, spec, v);
  return buffer;
}

/// Three significant digits or more, without an exponent: 0.123, 1.23, 12.3, 123, 12345.
std::string number(double v) {
  const double a = std::abs(v);
  return format(a >= 100 ? "%.0f" : a >= 10 ? "%.1f" : a >= 1 ? "%.2f" : "%.3g", v);
}

std::string ratio_text(double v) { return format("%.2f", v); }

/// "min–max" of more than one measurement, each written by show, else "—".
template <class Show>
std::string range(const Spread& s, Show show) {
  if (s.count < 2) return "—";
  return show(s.min) + "–" + show(s.max);
}

std::string joined(const std::vector<std::string>& names, const char* separator) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : separator) + name;
  return out;
}

/// A target that is a ratio of benchmark rows: numerator / (Σ denominators) × scale per repetition.
struct RatioTarget {
  std::string description;
  std::string numerator;
  std::vector<std::string> denominators;  ///< empty: the numerator's floor (its label)
  double scale = 1.0;
  double limit = 1.0;
};

std::vector<RatioTarget> ratio_targets() {
  std::vector<RatioTarget> targets;
  const char* const discretizations[] = {"explicit_euler", "semi_implicit", "implicit"};
  for (const std::string d : discretizations) {
    targets.push_back({"super-twisting step, n = 1 (paper's model), " + d + ", / floor",
                       "StepCost/sto_paper_" + d + "_n1",
                       {},
                       1.0,
                       1.5});
  }
  for (const std::string d : discretizations) {
    targets.push_back({"super-twisting cost per coordinate at n = 12 / at n = 1, " + d,
                       "StepCost/sto_" + d + "_n12",
                       {"StepCost/sto_" + d + "_n1"},
                       1.0 / 12.0,
                       0.4});
  }
  for (const std::string b : {"luenberger", "high_gain"}) {
    targets.push_back({b + " step, n = 1 (paper's model), / floor", "StepCost/" + b + "_paper_n1", {}, 1.0, 1.5});
    for (const std::string n : {"1", "2", "6", "12"}) {
      targets.push_back({b + " step, n = " + n + ", / floor", "StepCost/" + b + "_n" + n, {}, 1.0, 1.5});
    }
  }
  targets.push_back(
      {"EKF step, n = 1 (paper's model), / hand-written scalar EKF", "StepCost/ekf_paper_n1", {}, 1.0, 1.2});
  targets.push_back({"EKF step, n = 1, / hand-written scalar EKF", "StepCost/ekf_n1", {}, 1.0, 1.2});
  targets.push_back({"EKF step, n = 12, / n hand-written scalar EKFs", "StepCost/ekf_n12", {}, 1.0, 1.5});
  targets.push_back({"friction-augmented EKF step, n = 1 (paper's model), / hand-written scalar 3-state EKF",
                     "StepCost/ekf_friction_paper_n1",
                     {},
                     1.0,
                     1.2});
  for (const std::string d : discretizations) {
    targets.push_back({"super-twisting run (truth + sampling + observer), " + d + ", / floor loop with the same plant",
                       "Simulation/sto_" + d,
                       {},
                       1.0,
                       3.0});
  }
  targets.push_back({"study cell (truth, 9 estimators, metrics) / Σ its estimators' step costs + the truth's",
                     "Study/monte_carlo_cell",
                     {},
                     1.0,
                     1.3});
  targets.push_back({"study, replicates stepped together (run_replicates) / one by one, truth shared",
                     "Study/monte_carlo_replicates_together",
                     {"Study/monte_carlo_replicates_one_by_one"},
                     1.0,
                     kNaN});
  // Monte Carlo replicates stepped together in structure-of-arrays form against one after another
  // (bench/timing/replicate_batching_benchmark.cc): measured, with no target.
  const std::string batching = "ReplicateBatching/";
  for (const auto& [row, what] : {std::pair{"ekf", "EKF"}, std::pair{"sto", "super-twisting (explicit floor)"}}) {
    for (const std::string k : {"2", "4", "8"}) {
      targets.push_back({std::string("replicate batching, ") + what + ", K = " + k + " replicates: batched / separate",
                         batching + row + "_batched_K" + k,
                         {batching + row + "_separate_K" + k},
                         1.0,
                         kNaN});
    }
  }
  // Our sine against the C library's (bench/timing/trig_benchmark.cc): the EKF's RK4 stages wait
  // for each sine in turn, so its latency must not exceed glibc's; its throughput is measured.
  targets.push_back({"portable_sincos / glibc's sin and cos, latency (a dependent chain)",
                     "Trig/portable_sincos_latency",
                     {"Trig/glibc_sincos_latency"},
                     1.0,
                     1.0});
  targets.push_back({"portable_sincos / glibc's sin and cos, latency within ±0.8 rad (glibc's shortest path)",
                     "Trig/portable_sincos_latency_small",
                     {"Trig/glibc_sincos_latency_small"},
                     1.0,
                     kNaN});
  targets.push_back({"portable_sincos / glibc's sin and cos, throughput (independent arguments)",
                     "Trig/portable_sincos_throughput",
                     {"Trig/glibc_sincos_throughput"},
                     1.0,
                     kNaN});
  return targets;
}

PerformanceTarget not_measured(std::string description, double limit, std::string unit, std::string why,
                               bool missing_input) {
  PerformanceTarget t;
  t.description = std::move(description);
  t.limit = limit;
  t.unit = std::move(unit);
  t.not_measured = std::move(why);
  t.missing_input = missing_input;
  return t;
}

PerformanceTarget evaluate_ratio(const RatioTarget& spec, const std::map<std::string, const BenchmarkRow*>& rows,
                                 const std::string& path) {
  const auto missing = [&](const std::string& name) {
    return not_measured(spec.description, spec.limit, "", "`" + name + "` is not in " + path, true);
  };
  const auto numerator = rows.find(spec.numerator);
  if (numerator == rows.end()) return missing(spec.numerator);
  const std::vector<std::string>& names = spec.denominators.empty() ? numerator->second->floor : spec.denominators;
  if (names.empty()) {
    return not_measured(spec.description, spec.limit, "", "`" + spec.numerator + "` has no floor= label in " + path,
                        true);
  }
  std::vector<const BenchmarkRow*> denominators;
  for (const std::string& name : names) {
    const auto it = rows.find(name);
    if (it == rows.end()) return missing(name);
    denominators.push_back(it->second);
  }
  PerformanceTarget t;
  t.description = spec.description;
  t.limit = spec.limit;
  t.value = spread_of(paired_ratios(*numerator->second, denominators, spec.scale));
  if (t.value.count == 0) {
    t.not_measured = "`" + spec.numerator + "` and its floor share no repetition index in " + path;
    t.missing_input = true;
  }
  return t;
}

/// The study's target: 15 s of wall time per 1000 seeds of the Monte Carlo scenario on 2 cores.
constexpr double kStudySecondsPer1000Seeds = 15.0;
std::string study_description(int seeds) {
  return "Monte Carlo study, 9 estimators × " + std::to_string(seeds) + " seeds, `--threads 2`, wall time";
}

struct StudyTiming {
  int seeds = 0;
  std::vector<double> wall_seconds, cpu_seconds;
  std::vector<std::string> loads;  ///< "before → after" per run
};

StudyTiming read_study(const nlohmann::json& doc, const std::string& path) {
  JsonObjectReader r(doc, path + ": $");
  StudyTiming s;
  r.string("scenario");
  s.seeds = static_cast<int>(r.integer("seeds", 1, 1000000000));
  r.integer("threads", 1, 1024);
  r.string("git_commit");
  const nlohmann::json& runs = r.required("runs");
  if (!runs.is_array() || runs.empty()) throw JsonInputError(r.child_path("runs"), "expected a non-empty array");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    JsonObjectReader run(runs[i], r.child_path("runs") + "[" + std::to_string(i) + "]");
    s.wall_seconds.push_back(run.positive_number("wall_seconds"));
    s.cpu_seconds.push_back(run.positive_number("cpu_seconds"));
    s.loads.push_back(run.string("load_average_before") + " → " + run.string("load_average_after"));
    run.finish();
  }
  r.finish();
  return s;
}

/// `stobench identify` on a short and a long log: their peak memory's growth per logged sample is
/// what a longer log costs, without the process's fixed part (code, libraries, Ceres' setup).
struct IdentifiedLog {
  long samples = 0;
  double peak_kib = 0, wall_seconds = 0, cpu_seconds = 0;
};

struct LongLogIdentification {
  std::string law, load;
  IdentifiedLog small, large;
};

LongLogIdentification read_long_log(const nlohmann::json& doc, const std::string& path) {
  JsonObjectReader r(doc, path + ": $");
  LongLogIdentification l;
  r.string("command");
  l.law = r.string("law");
  r.string("git_commit");
  l.load = r.string("load_average_before") + " → " + r.string("load_average_after");
  const nlohmann::json& logs = r.required("logs");
  if (!logs.is_array() || logs.size() != 2) {
    throw JsonInputError(r.child_path("logs"), "expected an array of two logs, a short one and then the long one");
  }
  IdentifiedLog* const read[2] = {&l.small, &l.large};
  for (std::size_t i = 0; i < 2; ++i) {
    JsonObjectReader log(logs[i], r.child_path("logs") + "[" + std::to_string(i) + "]");
    read[i]->samples = log.integer("samples", 1, 1L << 40);
    read[i]->peak_kib = log.positive_number("peak_rss_kib");
    read[i]->wall_seconds = log.positive_number("wall_seconds");
    read[i]->cpu_seconds = log.positive_number("cpu_seconds");
    log.finish();
  }
  r.finish();
  if (l.large.samples <= l.small.samples) {
    throw JsonInputError(r.child_path("logs[1].samples"), "expected more samples than logs[0]'s " +
                                                              std::to_string(l.small.samples) + ", got " +
                                                              std::to_string(l.large.samples));
  }
  return l;
}

/// docs/identification.md: the peak resident set grows by at most 700 bytes per logged sample
/// with the Stribeck law (500 with Coulomb–viscous).
constexpr double kIdentifyBytesPerSample = 700.0;

Spread single(double v) { return spread_of({v}); }

PerformanceTarget measured(std::string description, Spread value, double limit, std::string unit) {
  PerformanceTarget t;
  t.description = std::move(description);
  t.value = value;
  t.limit = limit;
  t.unit = std::move(unit);
  return t;
}

}  // namespace

Spread spread_of(std::vector<double> values) {
  Spread s;
  s.count = static_cast<int>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  const std::size_t m = values.size() / 2;
  s.median = values.size() % 2 ? values[m] : 0.5 * (values[m - 1] + values[m]);
  s.min = values.front();
  s.max = values.back();
  return s;
}

std::map<int, double> summed_by_repetition(const std::vector<const BenchmarkRow*>& rows) {
  std::map<int, double> sums;
  if (rows.empty()) return sums;
  for (const auto& [repetition, ns] : rows.front()->ns_per_repetition) {
    double sum = ns;
    bool in_every_row = true;
    for (std::size_t i = 1; i < rows.size() && in_every_row; ++i) {
      const auto it = rows[i]->ns_per_repetition.find(repetition);
      in_every_row = it != rows[i]->ns_per_repetition.end();
      if (in_every_row) sum += it->second;
    }
    if (in_every_row) sums.emplace(repetition, sum);
  }
  return sums;
}

std::vector<double> paired_ratios(const BenchmarkRow& numerator, const std::vector<const BenchmarkRow*>& denominators,
                                  double scale) {
  const std::map<int, double> sums = summed_by_repetition(denominators);
  std::vector<double> ratios;
  for (const auto& [repetition, ns] : numerator.ns_per_repetition) {
    const auto it = sums.find(repetition);
    if (it != sums.end()) ratios.push_back(ns / it->second * scale);
  }
  return ratios;
}

std::vector<BenchmarkRow> read_benchmark_rows(const nlohmann::json& doc, const std::string& path) {
  const nlohmann::json& benchmarks = field(doc, "benchmarks", path + ": $");
  if (!benchmarks.is_array()) throw JsonInputError(path + ": $.benchmarks", "expected an array");
  std::vector<BenchmarkRow> rows;
  std::map<std::string, std::size_t> index;
  bool has_aggregates = false;
  for (std::size_t i = 0; i < benchmarks.size(); ++i) {
    const nlohmann::json& b = benchmarks[i];
    const std::string at = path + ": $.benchmarks[" + std::to_string(i) + "]";
    if (!b.is_object()) throw JsonInputError(at, "expected an object, got " + json_snippet(b));
    if (b.value("run_type", "iteration") == "aggregate") {
      has_aggregates = true;
      continue;
    }
    if (b.contains("error_occurred") && b["error_occurred"].is_boolean() && b["error_occurred"].get<bool>()) {
      throw JsonInputError(at, "benchmark " + b.value("name", "?") + " failed: " + b.value("error_message", ""));
    }
    const std::string name = text(b, "run_name", at);
    const double steps = read_number(field(b, "steps", at), at + ".steps");
    if (!(steps > 0)) throw JsonInputError(at + ".steps", "expected a count > 0");
    const double ns = read_number(field(b, "cpu_time", at), at + ".cpu_time") *
                      nanoseconds_per_unit(text(b, "time_unit", at), at + ".time_unit") / steps;
    const double repetition = read_number(field(b, "repetition_index", at), at + ".repetition_index");
    if (!(repetition >= 0) || repetition != std::floor(repetition) || repetition > 1e6) {
      throw JsonInputError(at + ".repetition_index",
                           "expected a whole number >= 0, got " + json_snippet(b["repetition_index"]));
    }
    auto [it, inserted] = index.emplace(name, rows.size());
    if (inserted) {
      BenchmarkRow r;
      r.name = name;
      r.floor = floor_of(b.value("label", ""), at + ".label");
      r.n = static_cast<int>(read_number(field(b, "n", at), at + ".n"));
      rows.push_back(r);
    }
    if (!rows[it->second].ns_per_repetition.emplace(static_cast<int>(repetition), ns).second) {
      throw JsonInputError(at, "a second entry for repetition " + std::to_string(static_cast<int>(repetition)) +
                                   " of " + name + ": the file is two runs in one");
    }
  }
  if (rows.empty() && has_aggregates) {
    throw JsonInputError(path + ": $.benchmarks",
                         "only aggregates, no repetitions: the report pairs each row with its floor per repetition; "
                         "rerun stobench_benchmarks without --benchmark_report_aggregates_only");
  }
  return rows;
}

std::vector<PerformanceTarget> evaluate_targets(const BenchReportInputs& inputs) {
  const std::vector<BenchmarkRow> rows = read_benchmark_rows(inputs.benchmarks, inputs.benchmarks_path);
  std::map<std::string, const BenchmarkRow*> by_name;
  for (const BenchmarkRow& r : rows) by_name[r.name] = &r;
  std::vector<PerformanceTarget> targets;
  for (const RatioTarget& spec : ratio_targets())
    targets.push_back(evaluate_ratio(spec, by_name, inputs.benchmarks_path));
  targets.push_back(not_measured("EKF step / mherb/kalman's EKF on the same model", 0.7, "",
                                 "no such baseline in stobench_benchmarks: mherb/kalman is not packaged for Debian, "
                                 "and the build downloads nothing",
                                 false));

  if (inputs.study) {
    const StudyTiming s = read_study(*inputs.study, inputs.study_path);
    PerformanceTarget t = measured(study_description(s.seeds), spread_of(s.wall_seconds),
                                   kStudySecondsPer1000Seeds * s.seeds / 1000.0, " s");
    for (std::size_t i = 0; i < s.wall_seconds.size(); ++i) {
      t.conditions += (i ? "; " : "") + number(s.wall_seconds[i]) + " s wall, " + number(s.cpu_seconds[i]) +
                      " s CPU, load average " + s.loads[i];
    }
    targets.push_back(t);
  } else {
    targets.push_back(not_measured(study_description(1000), kStudySecondsPer1000Seeds, " s",
                                   "no study timing given (--study)", true));
  }

  const std::string memory = "identification of a long log, growth of the peak memory per logged sample";
  const std::string time = "identification of a long log, CPU time per logged sample";
  if (inputs.long_log) {
    const LongLogIdentification l = read_long_log(*inputs.long_log, inputs.long_log_path);
    const double bytes_per_sample =
        (l.large.peak_kib - l.small.peak_kib) * 1024.0 / static_cast<double>(l.large.samples - l.small.samples);
    PerformanceTarget m =
        measured(memory + " (" + l.law + ")", single(bytes_per_sample), kIdentifyBytesPerSample, " B");
    m.conditions = "peak " + number(l.small.peak_kib / 1024.0) + " MiB on " + std::to_string(l.small.samples) +
                   " samples, " + number(l.large.peak_kib / 1024.0) + " MiB on " + std::to_string(l.large.samples) +
                   "; load average " + l.load;
    targets.push_back(m);
    PerformanceTarget t =
        measured(time + " (" + l.law + ")", single(l.large.cpu_seconds / static_cast<double>(l.large.samples) * 1e6),
                 kNaN, " µs");
    t.conditions = number(l.large.cpu_seconds) + " s of CPU, " + number(l.large.wall_seconds) + " s wall, on " +
                   std::to_string(l.large.samples) + " samples";
    targets.push_back(t);
  } else {
    const std::string why = "no long-log identification given (--long-log)";
    targets.push_back(not_measured(memory, kIdentifyBytesPerSample, " B", why, true));
    targets.push_back(not_measured(time, kNaN, " µs", why, true));
  }
  return targets;
}

std::string render_benchmark_report(const BenchReportInputs& inputs, bool require_every_target) {
  const std::string& path = inputs.benchmarks_path;
  const std::vector<BenchmarkRow> rows = read_benchmark_rows(inputs.benchmarks, path);
  const std::vector<PerformanceTarget> targets = evaluate_targets(inputs);
  if (require_every_target) {
    for (const PerformanceTarget& t : targets) {
      if (t.missing_input) {
        throw std::invalid_argument("bench-report: the target \"" + t.description +
                                    "\" is not measured: " + t.not_measured +
                                    " (run scripts/bench.sh unfiltered, or rename the target in "
                                    "bench/timing/bench_report.cc with its benchmark)");
      }
    }
  }
  std::map<std::string, const BenchmarkRow*> by_name;  // also the table's order: by name, not the shuffled run's
  for (const BenchmarkRow& r : rows) by_name[r.name] = &r;
  const nlohmann::json context = inputs.benchmarks.value("context", nlohmann::json::object());
  const auto context_text = [&](const char* key) {
    if (!context.is_object() || !context.contains(key)) return std::string("unknown");
    return context[key].is_string() ? context[key].get<std::string>() : context[key].dump();
  };
  std::set<int> repetitions;
  for (const BenchmarkRow& r : rows) {
    for (const auto& entry : r.ns_per_repetition) repetitions.insert(entry.first);
  }
  const int count = static_cast<int>(repetitions.size());

  std::string out = "# Step cost, simulation, study and identification\n\n";
  out += "Generated by `stobench bench-report` from `" + path + "` (Google Benchmark, CPU time)";
  if (inputs.study) out += ", `" + inputs.study_path + "`";
  if (inputs.long_log) out += ", `" + inputs.long_log_path + "`";
  out += ".\n\n";
  out += "- commit `" + context_text("stobench_git_commit") + "`, " + context_text("stobench_compiler") + ", flags `" +
         context_text("stobench_flags") + "`\n";
  out += "- " + context_text("cpu_model") + ", " + context_text("num_cpus") + " CPUs at " +
         context_text("mhz_per_cpu") + " MHz, load average " + context_text("load_avg") + " at the start, " +
         context_text("date") + "\n";
  out += "- " + std::to_string(count) +
         " repetitions of every benchmark, interleaved in one shuffled order; a time is the median over the "
         "repetitions, with their range; a ratio is formed per repetition (a row's r-th repetition over its "
         "floor's r-th) and given as the median of those ratios, with their range";
  if (count < kMinRepetitions) {
    out += ". **Fewer than " + std::to_string(kMinRepetitions) + " repetitions: not a published measurement**";
  }
  out += "\n\n";
  out += "| benchmark | n | ns/step | range | floor | floor ns/step | ratio | range |\n";
  out += "|---|---:|---:|---:|---|---:|---:|---:|\n";
  for (const auto& named : by_name) {
    const BenchmarkRow& r = *named.second;
    std::vector<double> own;
    for (const auto& entry : r.ns_per_repetition) own.push_back(entry.second);
    const Spread time = spread_of(own);
    std::vector<const BenchmarkRow*> floor;
    for (const std::string& name : r.floor) {
      if (by_name.count(name)) floor.push_back(by_name.at(name));
    }
    Spread floor_time, ratio;
    if (!r.floor.empty() && floor.size() == r.floor.size()) {
      // The floor's time per repetition is the sum of its rows' (one row, or a cell's estimators and truth).
      std::vector<double> sums;
      for (const auto& entry : summed_by_repetition(floor)) sums.push_back(entry.second);
      floor_time = spread_of(sums);
      ratio = spread_of(paired_ratios(r, floor));
    }
    out += "| " + r.name + " | " + std::to_string(r.n) + " | " + number(time.median) + " | " + range(time, number) +
           " | " + (r.floor.empty() ? "—" : joined(r.floor, " + ")) + " | " + number(floor_time.median) + " | " +
           ratio_text(ratio.median) + " | " + range(ratio, ratio_text) +
           // A floor is the same math with nothing left out: one slower than its row in every
           // repetition is not a floor, and the ratio says nothing.
           (ratio.count > 0 && ratio.max < 1.0 ? " (the floor is slower in every repetition: not a floor)" : "") +
           " |\n";
  }
  out += "\n## Targets\n\n| target | median | range | runs | limit | met | measured with |\n";
  out += "|---|---:|---:|---:|---:|---|---|\n";
  for (const PerformanceTarget& t : targets) {
    const auto value = [&](double v) { return t.unit.empty() ? ratio_text(v) : number(v) + t.unit; };
    std::string met;
    if (!t.not_measured.empty()) {
      met = "not measured: " + t.not_measured;
    } else if (!std::isfinite(t.limit)) {
      met = "no target";
    } else {
      met = t.value.median <= t.limit ? "yes" : "**no**";
    }
    out += "| " + t.description + " | " + value(t.value.median) + " | " + range(t.value, value) + " | " +
           (t.value.count ? std::to_string(t.value.count) : "—") + " | " +
           (std::isfinite(t.limit) ? "≤ " + value(t.limit) : "—") + " | " + met + " | " +
           (t.conditions.empty() ? "see the header" : t.conditions) + " |\n";
  }
  return out;
}

}  // namespace stobench
