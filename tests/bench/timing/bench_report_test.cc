// The benchmark report: ns per step from Google Benchmark's JSON layout, medians, ratios to the
// floors named in the labels, and the targets. Inputs are small hand-made documents in the
// layout Google Benchmark 1.7 writes, with times chosen so every expected number is exact.

#include "bench/timing/bench_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace stobench {
namespace {

nlohmann::json entry(const std::string& name, double cpu_time, const std::string& unit, double steps, int n,
                     const std::string& floor = "", const std::string& aggregate = "") {
  nlohmann::json e = {{"name", aggregate.empty() ? name : name + "_" + aggregate},
                      {"run_name", name},
                      {"run_type", aggregate.empty() ? "iteration" : "aggregate"},
                      {"cpu_time", cpu_time},
                      {"real_time", cpu_time},
                      {"time_unit", unit},
                      {"steps", steps},
                      {"n", n}};
  if (!aggregate.empty()) {
    e["aggregate_name"] = aggregate;
    e["repetitions"] = 7;
  }
  if (!floor.empty()) e["label"] = "floor=" + floor;
  return e;
}

const BenchmarkRow& row(const std::vector<BenchmarkRow>& rows, const std::string& name) {
  for (const BenchmarkRow& r : rows) {
    if (r.name == name) return r;
  }
  throw std::logic_error("no row " + name);
}

TEST(BenchReport, MediansAggregatesAndConvertsUnitsToNanosecondsPerStep) {
  // 1000 steps in 15 us is 15 ns/step; the mean aggregate (99 us) must be ignored for the median.
  const nlohmann::json doc = {{"context", {{"stobench_git_commit", "abc"}}},
                              {"benchmarks",
                               {entry("StepCost/sto_paper_explicit_euler_n1", 15.0, "us", 1000, 1,
                                      "StepCost/floor_sto_explicit_euler_n1", "median"),
                                entry("StepCost/sto_paper_explicit_euler_n1", 99.0, "us", 1000, 1,
                                      "StepCost/floor_sto_explicit_euler_n1", "mean"),
                                entry("StepCost/floor_sto_explicit_euler_n1", 10000.0, "ns", 1000, 1, "", "median")}}};
  const std::vector<BenchmarkRow> rows = read_benchmark_rows(doc, "f.json");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_DOUBLE_EQ(row(rows, "StepCost/sto_paper_explicit_euler_n1").ns_per_step, 15.0);
  EXPECT_EQ(row(rows, "StepCost/sto_paper_explicit_euler_n1").floor, "StepCost/floor_sto_explicit_euler_n1");
  EXPECT_DOUBLE_EQ(row(rows, "StepCost/floor_sto_explicit_euler_n1").ns_per_step, 10.0);
  EXPECT_EQ(row(rows, "StepCost/floor_sto_explicit_euler_n1").repetitions, 7);
  const std::string markdown = render_benchmark_report(doc, "f.json");
  EXPECT_NE(markdown.find("| StepCost/sto_paper_explicit_euler_n1 | 1 | 15.00 |"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("| 10.00 | 1.50 |"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("commit `abc`"), std::string::npos);
  EXPECT_NE(markdown.find("median of 7 repetitions"), std::string::npos) << markdown;
}

TEST(BenchReport, WithoutAggregatesTakesTheMedianOfTheRepetitions) {
  const nlohmann::json doc = {{"benchmarks",
                               {entry("StepCost/x_n1", 30.0, "ns", 1, 1), entry("StepCost/x_n1", 10.0, "ns", 1, 1),
                                entry("StepCost/x_n1", 20.0, "ns", 1, 1)}}};
  const std::vector<BenchmarkRow> rows = read_benchmark_rows(doc, "f.json");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_DOUBLE_EQ(rows[0].ns_per_step, 20.0);
  EXPECT_EQ(rows[0].repetitions, 3);
}

TEST(BenchReport, TargetsUseRatiosAndPerCoordinateCost) {
  // n = 12 at 48 ns/step is 4 ns per coordinate, 0.4 of the 10 ns at n = 1: exactly at the limit.
  const nlohmann::json doc = {
      {"benchmarks",
       {entry("StepCost/sto_explicit_euler_n1", 10.0, "ns", 1, 1),
        entry("StepCost/sto_explicit_euler_n12", 48.0, "ns", 1, 12),
        entry("StepCost/sto_paper_implicit_n1", 40.0, "ns", 1, 1, "StepCost/floor_sto_implicit_n1"),
        entry("StepCost/floor_sto_implicit_n1", 20.0, "ns", 1, 1)}}};
  const std::vector<PerformanceTarget> targets = evaluate_targets(read_benchmark_rows(doc, "f.json"));
  int checked = 0;
  for (const PerformanceTarget& t : targets) {
    if (t.description == "STO cost per coordinate at n = 12 / at n = 1, explicit_euler") {
      EXPECT_DOUBLE_EQ(t.value, 0.4);
      ++checked;
    } else if (t.description == "STO step, n = 1 (paper's model), implicit, / floor") {
      EXPECT_DOUBLE_EQ(t.value, 2.0);
      EXPECT_GT(t.value, t.limit);
      ++checked;
    } else if (t.description.find("semi_implicit") != std::string::npos) {
      EXPECT_TRUE(std::isnan(t.value)) << t.description;  // not in the document: not measured
    }
  }
  EXPECT_EQ(checked, 2);
  EXPECT_NE(render_benchmark_report(doc, "f.json").find("not measured"), std::string::npos);
}

TEST(BenchReport, BaselineTargetsAreRatiosToTheirFloors) {
  // EKF on the paper's model at 30 ns against a 25 ns floor: 1.2, exactly at its limit;
  // high-gain at n = 12: 160 against 100 ns, 1.6, over its 1.5.
  const nlohmann::json doc = {{"benchmarks",
                               {entry("StepCost/ekf_paper_n1", 30.0, "ns", 1, 1, "StepCost/floor_ekf_n1"),
                                entry("StepCost/floor_ekf_n1", 25.0, "ns", 1, 1),
                                entry("StepCost/high_gain_n12", 160.0, "ns", 1, 12, "StepCost/floor_high_gain_n12"),
                                entry("StepCost/floor_high_gain_n12", 100.0, "ns", 1, 12)}}};
  int checked = 0;
  for (const PerformanceTarget& t : evaluate_targets(read_benchmark_rows(doc, "f.json"))) {
    if (t.description == "ekf step, n = 1 (paper's model), / scalar floor") {
      EXPECT_DOUBLE_EQ(t.value, 1.2);
      EXPECT_DOUBLE_EQ(t.limit, 1.2);
      ++checked;
    } else if (t.description == "high_gain step, n = 12, / floor") {
      EXPECT_DOUBLE_EQ(t.value, 1.6);
      EXPECT_GT(t.value, t.limit);
      ++checked;
    } else if (t.description.rfind("luenberger", 0) == 0) {
      EXPECT_TRUE(std::isnan(t.value)) << t.description;  // not in the document: not measured
    }
  }
  EXPECT_EQ(checked, 2);
}

TEST(BenchReport, RejectsAFileWithoutStepCountsNamingThePath) {
  nlohmann::json doc = {{"benchmarks", {entry("StepCost/x_n1", 30.0, "ns", 1, 1)}}};
  doc["benchmarks"][0].erase("steps");
  try {
    read_benchmark_rows(doc, "f.json");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("f.json: $.benchmarks[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("steps"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stobench
