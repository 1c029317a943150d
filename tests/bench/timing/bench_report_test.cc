// The benchmark report: ns per step from Google Benchmark's JSON layout, every repetition kept,
// ratios formed per repetition against the floors the labels name (a sum of rows for a study
// cell), medians and ranges, the targets, and the study and long-log files of scripts/bench.sh.
// Inputs are small hand-made documents in the layout Google Benchmark 1.7 writes, with times
// chosen so every expected number is exact in binary floating point (EXPECT_DOUBLE_EQ).

#include "bench/timing/bench_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace stobench {
namespace {

/// One repetition of a benchmark, as Google Benchmark writes it without aggregates_only.
nlohmann::json repetition(const std::string& name, int index, double cpu_time, const std::string& floor = "", int n = 1,
                          const std::string& unit = "ns", double steps = 1) {
  nlohmann::json e = {{"name", name},
                      {"run_name", name},
                      {"run_type", "iteration"},
                      {"repetitions", 3},
                      {"repetition_index", index},
                      {"cpu_time", cpu_time},
                      {"real_time", cpu_time},
                      {"time_unit", unit},
                      {"steps", steps},
                      {"n", n}};
  if (!floor.empty()) e["label"] = "floor=" + floor;
  return e;
}

/// The same benchmark over repetitions 0, 1, 2, ...
void add(nlohmann::json& benchmarks, const std::string& name, std::initializer_list<double> times,
         const std::string& floor = "", int n = 1) {
  int index = 0;
  for (double t : times) benchmarks.push_back(repetition(name, index++, t, floor, n));
}

nlohmann::json median_aggregate(const std::string& name, double cpu_time) {
  return {{"name", name + "_median"},
          {"run_name", name},
          {"run_type", "aggregate"},
          {"aggregate_name", "median"},
          {"repetitions", 3},
          {"cpu_time", cpu_time},
          {"real_time", cpu_time},
          {"time_unit", "ns"},
          {"steps", 1},
          {"n", 1}};
}

BenchReportInputs inputs_of(const nlohmann::json& benchmarks) {
  BenchReportInputs in;
  in.benchmarks = {{"context", {{"stobench_git_commit", "abc"}, {"load_avg", {0.5, 0.25, 0.125}}}},
                   {"benchmarks", benchmarks}};
  in.benchmarks_path = "f.json";
  return in;
}

const BenchmarkRow& row(const std::vector<BenchmarkRow>& rows, const std::string& name) {
  for (const BenchmarkRow& r : rows) {
    if (r.name == name) return r;
  }
  throw std::logic_error("no row " + name);
}

const PerformanceTarget& target(const std::vector<PerformanceTarget>& targets, const std::string& description) {
  for (const PerformanceTarget& t : targets) {
    if (t.description.rfind(description, 0) == 0) return t;
  }
  throw std::logic_error("no target " + description);
}

std::string error_of(const BenchReportInputs& in, bool require_every_target = false) {
  try {
    render_benchmark_report(in, require_every_target);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(BenchReport, SpreadIsTheMedianAndRangeOfTheMeasurements) {
  const Spread odd = spread_of({30.0, 10.0, 20.0});
  EXPECT_DOUBLE_EQ(odd.median, 20.0);
  EXPECT_DOUBLE_EQ(odd.min, 10.0);
  EXPECT_DOUBLE_EQ(odd.max, 30.0);
  EXPECT_EQ(odd.count, 3);
  EXPECT_DOUBLE_EQ(spread_of({40.0, 10.0, 30.0, 20.0}).median, 25.0);  // even: the mean of the middle two
  EXPECT_TRUE(std::isnan(spread_of({}).median));
  EXPECT_EQ(spread_of({}).count, 0);
}

TEST(BenchReport, ConvertsUnitsToNanosecondsPerStepAndIgnoresAggregates) {
  // 1000 steps in 15 us is 15 ns/step; the median aggregate (99 ns) is not a repetition.
  nlohmann::json benchmarks = nlohmann::json::array();
  benchmarks.push_back(repetition("StepCost/x_n1", 0, 15.0, "", 1, "us", 1000));
  benchmarks.push_back(repetition("StepCost/x_n1", 1, 0.02, "", 1, "ms", 1000));
  benchmarks.push_back(median_aggregate("StepCost/x_n1", 99.0));
  const std::vector<BenchmarkRow> rows = read_benchmark_rows(inputs_of(benchmarks).benchmarks, "f.json");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].ns_per_repetition.at(0), 15.0);
  EXPECT_DOUBLE_EQ(rows[0].ns_per_repetition.at(1), 20.0);
  EXPECT_EQ(rows[0].ns_per_repetition.size(), 2u);
}

TEST(BenchReport, PairsEachRepetitionWithTheFloorsSameRepetition) {
  // Per repetition 10/10, 30/15, 20/40: ratios 1, 2, 0.5, median 1. The ratio of the medians
  // (20 / 15) would be 1.33, and pairing the sorted times 1.33 too: both differ.
  nlohmann::json benchmarks = nlohmann::json::array();
  add(benchmarks, "StepCost/sto_paper_explicit_euler_n1", {10.0, 30.0, 20.0}, "StepCost/floor_sto_explicit_euler_n1");
  add(benchmarks, "StepCost/floor_sto_explicit_euler_n1", {10.0, 15.0, 40.0});
  const BenchReportInputs in = inputs_of(benchmarks);
  const PerformanceTarget t =
      target(evaluate_targets(in), "super-twisting step, n = 1 (paper's model), explicit_euler");
  EXPECT_DOUBLE_EQ(t.value.median, 1.0);
  EXPECT_DOUBLE_EQ(t.value.min, 0.5);
  EXPECT_DOUBLE_EQ(t.value.max, 2.0);
  EXPECT_EQ(t.value.count, 3);
  EXPECT_DOUBLE_EQ(t.limit, 1.5);
  const std::string markdown = render_benchmark_report(in);
  // The row: its median time and range, the floor's, the median ratio and its range.
  EXPECT_NE(markdown.find("| StepCost/sto_paper_explicit_euler_n1 | 1 | 20.0 | 10.0–30.0 | "
                          "StepCost/floor_sto_explicit_euler_n1 | 15.0 | 1.00 | 0.50–2.00 |"),
            std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("3 repetitions of every benchmark, interleaved"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("commit `abc`"), std::string::npos);
  EXPECT_NE(markdown.find("load average [0.5,0.25,0.125]"), std::string::npos) << markdown;
}

TEST(BenchReport, MarksAFloorSlowerThanItsRowInEveryRepetition) {
  // 9 against 10 and 19 against 20: ratios 0.9 and 0.95, below 1 in both repetitions.
  nlohmann::json benchmarks = nlohmann::json::array();
  add(benchmarks, "StepCost/sto_implicit_n6", {9.0, 19.0}, "StepCost/floor_sto_implicit_n6", 6);
  add(benchmarks, "StepCost/floor_sto_implicit_n6", {10.0, 20.0}, "", 6);
  const char* mark = "(the floor is slower in every repetition: not a floor)";
  EXPECT_NE(render_benchmark_report(inputs_of(benchmarks)).find(mark), std::string::npos);
  // One repetition at or above 1 (21 against 20) is not a slower floor.
  benchmarks[1]["cpu_time"] = 21.0;
  EXPECT_EQ(render_benchmark_report(inputs_of(benchmarks)).find(mark), std::string::npos);
}

TEST(BenchReport, PairsOnlyTheRepetitionsBothRowsHave) {
  BenchmarkRow a{"a", {}, 1, {{0, 10.0}, {1, 20.0}, {3, 40.0}}};
  BenchmarkRow b{"b", {}, 1, {{1, 10.0}, {2, 10.0}, {3, 10.0}}};
  const std::vector<double> ratios = paired_ratios(a, {&b}, 0.5);
  ASSERT_EQ(ratios.size(), 2u);
  EXPECT_DOUBLE_EQ(ratios[0], 1.0);  // repetition 1: 20 / 10 × 0.5
  EXPECT_DOUBLE_EQ(ratios[1], 2.0);  // repetition 3
}

TEST(BenchReport, AStudyCellsFloorIsTheSumOfItsRowsPerRepetition) {
  // The cell at 26 and 42 ns per sample against (1 + 2 + 10) and (2 + 3 + 9): ratio 2 and 3.
  nlohmann::json benchmarks = nlohmann::json::array();
  add(benchmarks, "Study/monte_carlo_cell", {26.0, 42.0}, "StepCost/a_n1+StepCost/b_n1+Simulation/plant_only");
  add(benchmarks, "StepCost/a_n1", {1.0, 2.0});
  add(benchmarks, "StepCost/b_n1", {2.0, 3.0});
  add(benchmarks, "Simulation/plant_only", {10.0, 9.0});
  const BenchReportInputs in = inputs_of(benchmarks);
  const std::vector<BenchmarkRow> rows = read_benchmark_rows(in.benchmarks, "f.json");
  EXPECT_EQ(row(rows, "Study/monte_carlo_cell").floor,
            (std::vector<std::string>{"StepCost/a_n1", "StepCost/b_n1", "Simulation/plant_only"}));
  const PerformanceTarget t = target(evaluate_targets(in), "study cell");
  EXPECT_DOUBLE_EQ(t.value.median, 2.5);
  EXPECT_DOUBLE_EQ(t.value.min, 2.0);
  EXPECT_DOUBLE_EQ(t.value.max, 3.0);
  EXPECT_DOUBLE_EQ(t.limit, 1.3);
  EXPECT_NE(render_benchmark_report(in).find("| 2.50 | 2.00–3.00 | 2 | ≤ 1.30 | **no** |"), std::string::npos);
}

TEST(BenchReport, ReplicateBatchingIsARatioPerRepetitionWithNoTarget) {
  // Batched at 50 and 60 ns per replicate-step against separate at 100 and 80: 0.5 and 0.75.
  nlohmann::json benchmarks = nlohmann::json::array();
  add(benchmarks, "ReplicateBatching/ekf_batched_K4", {50.0, 60.0}, "", 4);
  add(benchmarks, "ReplicateBatching/ekf_separate_K4", {100.0, 80.0}, "", 4);
  const BenchReportInputs in = inputs_of(benchmarks);
  const PerformanceTarget t = target(evaluate_targets(in), "replicate batching, EKF, K = 4 replicates");
  EXPECT_DOUBLE_EQ(t.value.median, 0.625);
  EXPECT_DOUBLE_EQ(t.value.min, 0.5);
  EXPECT_DOUBLE_EQ(t.value.max, 0.75);
  EXPECT_FALSE(std::isfinite(t.limit));
  EXPECT_NE(render_benchmark_report(in).find("| 0.62 | 0.50–0.75 | 2 | — | no target |"), std::string::npos);
}

TEST(BenchReport, PortableSineIsARatioToTheCLibrarysPerRepetition) {
  // Latency 30 and 20 ns against glibc's 40 and 16: 0.75 and 1.25, median 1, within its limit of
  // 1; throughput 5 and 6 against 10 and 8: 0.5 and 0.75, no target.
  nlohmann::json benchmarks = nlohmann::json::array();
  add(benchmarks, "Trig/portable_sincos_latency", {30.0, 20.0});
  add(benchmarks, "Trig/glibc_sincos_latency", {40.0, 16.0});
  add(benchmarks, "Trig/portable_sincos_throughput", {5.0, 6.0});
  add(benchmarks, "Trig/glibc_sincos_throughput", {10.0, 8.0});
  const std::vector<PerformanceTarget> targets = evaluate_targets(inputs_of(benchmarks));
  const PerformanceTarget& latency = target(targets, "portable_sincos / glibc's sin and cos, latency");
  EXPECT_DOUBLE_EQ(latency.value.median, 1.0);
  EXPECT_DOUBLE_EQ(latency.value.min, 0.75);
  EXPECT_DOUBLE_EQ(latency.value.max, 1.25);
  EXPECT_DOUBLE_EQ(latency.limit, 1.0);
  EXPECT_TRUE(target(targets, "portable_sincos / glibc's sin and cos, latency within").missing_input);
  const PerformanceTarget& throughput = target(targets, "portable_sincos / glibc's sin and cos, throughput");
  EXPECT_DOUBLE_EQ(throughput.value.median, 0.625);
  EXPECT_FALSE(std::isfinite(throughput.limit));
}

TEST(BenchReport, PerCoordinateTargetDividesTheRowsOfTheSameRepetition) {
  // n = 12 at 48 and 96 ns against n = 1 at 10 and 40: per coordinate 0.4 and 0.2, median 0.3.
  nlohmann::json benchmarks = nlohmann::json::array();
  add(benchmarks, "StepCost/sto_explicit_euler_n1", {10.0, 40.0});
  add(benchmarks, "StepCost/sto_explicit_euler_n12", {48.0, 96.0}, "", 12);
  const PerformanceTarget t = target(evaluate_targets(inputs_of(benchmarks)),
                                     "super-twisting cost per coordinate at n = 12 / at n = 1, explicit");
  EXPECT_DOUBLE_EQ(t.value.median, 0.3);
  EXPECT_DOUBLE_EQ(t.value.max, 0.4);
  EXPECT_LE(t.value.median, t.limit);
}

TEST(BenchReport, AMissingBenchmarkIsNamedAndAnErrorWhenEveryTargetIsRequired) {
  nlohmann::json benchmarks = nlohmann::json::array();
  add(benchmarks, "StepCost/ekf_n12", {30.0, 30.0, 30.0}, "StepCost/floor_ekf_n12", 12);
  const BenchReportInputs in = inputs_of(benchmarks);
  const PerformanceTarget t = target(evaluate_targets(in), "EKF step, n = 12");
  EXPECT_TRUE(t.missing_input);
  EXPECT_NE(t.not_measured.find("`StepCost/floor_ekf_n12` is not in f.json"), std::string::npos) << t.not_measured;
  // Rendered without the requirement, the row says so; with it, the command fails naming the target.
  EXPECT_NE(render_benchmark_report(in).find("not measured: `StepCost/floor_ekf_n12` is not in f.json"),
            std::string::npos);
  const std::string error = error_of(in, true);
  EXPECT_NE(error.find("is not measured"), std::string::npos) << error;
  EXPECT_NE(error.find("`StepCost/"), std::string::npos) << error;
  // The baseline that does not exist is not a missing input.
  EXPECT_FALSE(target(evaluate_targets(in), "EKF step / mherb").missing_input);
}

TEST(BenchReport, FewerThanThreeRepetitionsAreNotAPublishedMeasurement) {
  nlohmann::json benchmarks = nlohmann::json::array();
  add(benchmarks, "StepCost/x_n1", {10.0, 20.0});
  EXPECT_NE(render_benchmark_report(inputs_of(benchmarks)).find("Fewer than 3 repetitions"), std::string::npos);
  add(benchmarks, "StepCost/y_n1", {10.0, 20.0, 30.0});
  EXPECT_EQ(render_benchmark_report(inputs_of(benchmarks)).find("Fewer than 3 repetitions"), std::string::npos);
}

TEST(BenchReport, RejectsFilesItCannotPairNamingThePlaceAndTheFix) {
  nlohmann::json only_aggregates = nlohmann::json::array({median_aggregate("StepCost/x_n1", 10.0)});
  std::string error = error_of(inputs_of(only_aggregates));
  EXPECT_NE(error.find("f.json: $.benchmarks: only aggregates"), std::string::npos) << error;
  EXPECT_NE(error.find("without --benchmark_report_aggregates_only"), std::string::npos) << error;

  nlohmann::json twice =
      nlohmann::json::array({repetition("StepCost/x_n1", 0, 1.0), repetition("StepCost/x_n1", 0, 2.0)});
  error = error_of(inputs_of(twice));
  EXPECT_NE(error.find("f.json: $.benchmarks[1]: a second entry for repetition 0"), std::string::npos) << error;

  nlohmann::json unindexed = nlohmann::json::array({repetition("StepCost/x_n1", 0, 1.0)});
  unindexed[0].erase("repetition_index");
  error = error_of(inputs_of(unindexed));
  EXPECT_NE(error.find("f.json: $.benchmarks[0]: missing \"repetition_index\""), std::string::npos) << error;

  nlohmann::json no_steps = nlohmann::json::array({repetition("StepCost/x_n1", 0, 1.0)});
  no_steps[0].erase("steps");
  error = error_of(inputs_of(no_steps));
  EXPECT_NE(error.find("f.json: $.benchmarks[0]: missing \"steps\""), std::string::npos) << error;

  nlohmann::json empty_floor = nlohmann::json::array({repetition("StepCost/x_n1", 0, 1.0, "StepCost/a+")});
  error = error_of(inputs_of(empty_floor));
  EXPECT_NE(error.find("f.json: $.benchmarks[0].label: the label \"floor=StepCost/a+\" names an empty floor row"),
            std::string::npos)
      << error;
}

TEST(BenchReport, StudyWallTimeIsTheMedianOfItsRunsAgainstATargetScaledToTheSeeds) {
  BenchReportInputs in = inputs_of(nlohmann::json::array());
  in.study = {{"scenario", "bench/scenarios/monte_carlo_throughput.json"},
              {"seeds", 100},
              {"threads", 2},
              {"git_commit", "abc"},
              {"runs",
               {{{"wall_seconds", 2.0},
                 {"cpu_seconds", 4.0},
                 {"load_average_before", "1 1 1"},
                 {"load_average_after", "2 2 2"}},
                {{"wall_seconds", 1.0},
                 {"cpu_seconds", 2.0},
                 {"load_average_before", "0 0 0"},
                 {"load_average_after", "1 1 1"}},
                {{"wall_seconds", 1.5},
                 {"cpu_seconds", 3.0},
                 {"load_average_before", "0 0 0"},
                 {"load_average_after", "1 1 1"}}}}};
  in.study_path = "s.json";
  const PerformanceTarget t = target(evaluate_targets(in), "Monte Carlo study");
  EXPECT_DOUBLE_EQ(t.value.median, 1.5);
  EXPECT_DOUBLE_EQ(t.limit, 1.5);  // 15 s per 1000 seeds
  EXPECT_NE(t.conditions.find("2.00 s wall, 4.00 s CPU, load average 1 1 1 → 2 2 2"), std::string::npos)
      << t.conditions;

  in.study->at("runs")[1].erase("wall_seconds");
  const std::string error = error_of(in);
  EXPECT_NE(error.find("s.json: $.runs[1]"), std::string::npos) << error;
  EXPECT_NE(error.find("wall_seconds"), std::string::npos) << error;
}

TEST(BenchReport, LongLogMemoryIsThePeaksGrowthPerLoggedSample) {
  // (50 000 − 10 000) KiB over 1 024 000 − 24 000 samples: 40 960 000 B / 1 000 000 = 40.96 B per sample.
  BenchReportInputs in = inputs_of(nlohmann::json::array());
  in.long_log = {{"command", "stobench identify LOG --model stribeck --no-law-comparison"},
                 {"law", "stribeck"},
                 {"git_commit", "abc"},
                 {"load_average_before", "1 1 1"},
                 {"load_average_after", "2 2 2"},
                 {"logs",
                  {{{"samples", 24000}, {"peak_rss_kib", 10000}, {"wall_seconds", 1.0}, {"cpu_seconds", 1.0}},
                   {{"samples", 1024000}, {"peak_rss_kib", 50000}, {"wall_seconds", 100.0}, {"cpu_seconds", 128.0}}}}};
  in.long_log_path = "l.json";
  const std::vector<PerformanceTarget> targets = evaluate_targets(in);
  const PerformanceTarget memory = target(targets, "identification of a long log, growth of the peak memory");
  EXPECT_DOUBLE_EQ(memory.value.median, 40.96);
  EXPECT_DOUBLE_EQ(memory.limit, 700.0);
  const PerformanceTarget time = target(targets, "identification of a long log, CPU time");
  EXPECT_DOUBLE_EQ(time.value.median, 125.0);  // 128 s / 1 024 000 samples in µs
  EXPECT_TRUE(std::isnan(time.limit));

  in.long_log->at("logs")[1]["samples"] = 24000;
  const std::string error = error_of(in);
  EXPECT_NE(error.find("l.json: $.logs[1].samples: expected more samples than logs[0]'s 24000"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace stobench
