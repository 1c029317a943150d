// Replicates stepped together (run_replicates, bench/study/cell_runner.h; ReplicatedModel,
// bench/study/replicated_model.h) must give the cells run_cell gives one by one, bit for bit: the
// batching is a speed-up, never a change of a number.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/result_table.h"
#include "bench/study/scenario.h"
#include "bench/study/study_runner.h"
#include "tests/bench/study/study_test_files.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

/// Every estimator of the registry at its default rule, the super-twisting observer in its three
/// schemes and Levant's differentiator in two, on the paper's pendulum with noise, quantization, a
/// delay and a disturbance (no jitter, so the replicates share the truth).
nlohmann::json every_estimator_study(const std::string& name) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1",
    "plant": {"type": "pendulum", "friction": {"law": "coulomb_viscous", "coulomb": 0.25, "viscous": 0.2}},
    "initial_state": {"q": [0.7853981633974483], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 5e-4, "duration": 0.5},
    "measurement": {"noise": {"kind": "gaussian", "std": 1e-4}, "quantization": {"counts_per_revolution": 65536},
                    "delay_samples": 1},
    "disturbance": {"bias": 0.1, "amplitude": 0.2, "frequency": 3.0},
    "seeds": {"base": 5, "count": 11},
    "metrics": {"position_band": 1e-3, "velocity_band": 0.1}
  })");
  const nlohmann::json rule = {{"rule", "default"},
                               {"f_plus", 17},
                               {"acceleration_bound", 82.886},
                               {"initial_position_spread", 0.7853981633974483},
                               {"initial_velocity_spread", 1.0}};
  nlohmann::json estimators = nlohmann::json::array();
  for (const char* name :
       {"super_twisting", "luenberger", "high_gain", "ekf", "ekf_friction", "kalman", "kalman_ca", "levant"}) {
    estimators.push_back({{"name", name}, {"params", rule}});
  }
  for (const char* scheme : {"semi_implicit", "implicit"}) {
    nlohmann::json params = rule;
    params["discretization"] = scheme;
    estimators.push_back({{"name", "super_twisting"}, {"label", std::string("sto_") + scheme}, {"params", params}});
    estimators.push_back({{"name", "levant"}, {"label", std::string("levant_") + scheme}, {"params", params}});
  }
  j["estimators"] = estimators;
  j["name"] = name;
  return j;
}

using testing::fresh_dir;
using testing::metrics_of;
using testing::rows_of;

std::vector<ReplicateSeed> replicates_of(const Scenario& s, int first, int count) {
  std::vector<ReplicateSeed> replicates;
  for (int r = first; r < first + count; ++r) replicates.push_back({r, replicate_seed(s.base_seed, r)});
  return replicates;
}

/// Every lane of every estimator, for a full block, a block and a padded one (its lanes past the
/// replicates repeat the last), a pair, and a block and a single replicate (which runs alone),
/// against the cell alone; the implicit schemes (whose fixed-point iteration couples the lanes) run
/// alone, every other estimator in the lanes.
TEST(ReplicateBatching, EveryLaneIsItsCellRunAloneBitForBit) {
  const Scenario s = parse_scenario(every_estimator_study("lanes"), "inline");
  const CaseSpec c = parse_case(s.grid[0].scenario, "inline");
  TruthCache cache(1);
  CellWorkspace workspace;
  constexpr int K = kReplicateLanes;
  for (const auto& [first, count] : {std::pair{0, K}, std::pair{2, K + 2}, std::pair{9, 2}, std::pair{1, K + 1}}) {
    const std::vector<ReplicateSeed> replicates = replicates_of(s, first, count);
    const std::vector<CellResult> cells = run_replicates(c, 0, replicates, &cache, &workspace);
    ASSERT_EQ(cells.size(), replicates.size());
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const CellResult alone = run_cell(c, 0, replicates[i].replicate, replicates[i].seed);
      EXPECT_EQ(cells[i].replicate, replicates[i].replicate);
      EXPECT_EQ(cells[i].seed, replicates[i].seed);
      EXPECT_EQ(metrics_of(cells[i]), metrics_of(alone)) << "replicate " << replicates[i].replicate;
      const int block = std::min<int>(K, count - static_cast<int>(i) / K * K);
      for (const EstimatorOutcome& e : cells[i].estimators) {
        const bool implicit =
            e.label.find("implicit") != std::string::npos && e.label.find("semi") == std::string::npos;
        EXPECT_EQ(e.lanes, implicit || block == 1 ? 1 : K) << e.label << ", replicate " << replicates[i].replicate;
      }
    }
  }
  // The replicates still differ: each lane has its own noise.
  const std::vector<CellResult> pair = run_replicates(c, 0, replicates_of(s, 0, 2), &cache, &workspace);
  EXPECT_NE(metrics_of(pair[0]), metrics_of(pair[1]));
}

/// A sample the screen rejects in any lane (faults) would make the lanes differ from the cells
/// alone (an estimator rejects a whole sample), so such a block runs each cell alone; so does a
/// block without a shared truth (jitter), or without a truth cache.
TEST(ReplicateBatching, BlocksWithRejectedSamplesOrTheirOwnTruthRunEachCellAlone) {
  nlohmann::json faulty = every_estimator_study("faults");
  faulty["measurement"]["faults"] = {{"probability", 1e-3}, {"kind", "nan"}};
  nlohmann::json jittered = every_estimator_study("jitter");
  jittered["measurement"]["jitter"] = 0.1;
  for (const nlohmann::json& j : {faulty, jittered}) {
    const Scenario s = parse_scenario(j, "inline");
    const CaseSpec c = parse_case(s.grid[0].scenario, "inline");
    TruthCache cache(1);
    const std::vector<ReplicateSeed> replicates = replicates_of(s, 0, 3);
    const std::vector<CellResult> cells = run_replicates(c, 0, replicates, &cache);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      EXPECT_EQ(metrics_of(cells[i]), metrics_of(run_cell(c, 0, replicates[i].replicate, replicates[i].seed)))
          << s.name << ", replicate " << i;
      for (const EstimatorOutcome& e : cells[i].estimators) EXPECT_EQ(e.lanes, 1) << s.name << ", " << e.label;
    }
  }
  const Scenario s = parse_scenario(every_estimator_study("no_cache"), "inline");
  for (const CellResult& cell :
       run_replicates(parse_case(s.grid[0].scenario, "inline"), 0, replicates_of(s, 0, 2), nullptr)) {
    for (const EstimatorOutcome& e : cell.estimators) EXPECT_EQ(e.lanes, 1) << e.label;
  }
}

/// The study's table is the same whether its cells run alone or in blocks, on one thread or two,
/// in one run or two shards (whose blocks hold every other replicate).
TEST(ReplicateBatching, TheStudyTableIsTheSameWithAndWithoutBlocks) {
  nlohmann::json j = every_estimator_study("study");
  j["sweep"] = {{"sampling.delta", {5e-4, 1e-3}}};
  const Scenario s = parse_scenario(j, "inline");
  const auto run = [&](const std::string& name, int threads, int per_task, Shard shard = {}) {
    StudyOptions o;
    o.out_dir = fresh_dir("batching_" + name).string();
    o.threads = threads;
    o.replicates_per_task = per_task;
    o.shard = shard;
    return run_study(s, o);
  };
  const StudyOutcome alone = run("alone", 1, 1), blocks = run("blocks", 1, kReplicateLanes),
                     two = run("two", 2, kReplicateLanes);
  ASSERT_FALSE(alone.table_path.empty());
  EXPECT_EQ(rows_of(blocks.table_path), rows_of(alone.table_path));
  EXPECT_EQ(rows_of(two.table_path), rows_of(alone.table_path));
  const StudyOutcome first = run("shard0", 1, kReplicateLanes, {0, 2}),
                     second = run("shard1", 1, kReplicateLanes, {1, 2});
  const std::string merged = (fs::path(alone.study_dir) / "merged.json").string();
  merge_studies({first.study_dir, second.study_dir}, merged);
  EXPECT_EQ(rows_of(merged), rows_of(alone.table_path));
  for (const StudyOutcome& o : {alone, blocks, two, first, second}) fs::remove_all(fs::path(o.study_dir).parent_path());
}

}  // namespace
}  // namespace stobench
