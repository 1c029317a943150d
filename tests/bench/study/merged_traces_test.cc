// merge gathers the traces the shards of a study kept (bench/study/merged_traces.h): the same bytes
// a single machine writes, duplicates that agree joined, and two different traces of one cell or a
// trace of another version of the scenario refused with both files named.

#include "bench/study/merged_traces.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/io/json_document.h"
#include "bench/study/cell_files.h"
#include "bench/study/study_runner.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

/// tests/cluster/small_study.json (2 noise levels × 3 seeds, 3000 samples a cell) tracing two cells.
Scenario traced_small_study() {
  const std::string file = std::string(STOBENCH_SOURCE_DIR) + "/tests/cluster/small_study.json";
  nlohmann::json j = read_json_file(file);
  j["name"] = "merged_traces";
  j["traces"] = {{"cells", {"g0_r0", "g1_r2"}}, {"stride", 7}};
  return parse_scenario(j, file);
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string study_in(const Scenario& s, const fs::path& out, Shard shard) {
  StudyOptions o;
  o.out_dir = out.string();
  o.threads = 1;
  o.shard = shard;
  return run_study(s, o).study_dir;
}

std::string refusal_of(const std::vector<std::string>& dirs, const fs::path& table) {
  try {
    merge_studies(dirs, table.string());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MergedTraces, TheShardsTracesAreGatheredBesideTheTableAsOneMachineWritesThem) {
  const Scenario s = traced_small_study();
  const fs::path base = fs::temp_directory_path() / ("stobench_merged_traces_" + std::to_string(::getpid()));
  fs::remove_all(base);
  const std::string whole = study_in(s, base / "whole", {});
  std::vector<std::string> shards;
  for (int i = 0; i < 3; ++i) shards.push_back(study_in(s, base / ("shard" + std::to_string(i)), {i, 3}));

  const fs::path merged = base / "merged" / "table.json";
  EXPECT_EQ(merge_studies(shards, merged.string()), 2);
  for (const auto& [grid, replicate] : {std::pair{0, 0}, std::pair{1, 2}}) {
    const fs::path trace = trace_file((base / "merged").string(), grid, replicate);
    EXPECT_EQ(bytes_of(trace), bytes_of(trace_file(whole, grid, replicate))) << trace;
    EXPECT_EQ(read_json_file(fs::path(trace).replace_extension(".json").string()).at("scenario_fingerprint"),
              s.fingerprint);
  }
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(base / "merged" / "traces")) ++files;
  EXPECT_EQ(files, 4u);  // two traces, each with its JSON

  // The whole study beside its shards holds the same cells and traces: the copies agree and join.
  std::vector<std::string> with_whole = shards;
  with_whole.push_back(whole);
  EXPECT_EQ(merge_studies(with_whole, (base / "again" / "table.json").string()), 2);

  // One digit of one copy changed: the two traces of the cell are refused, both named.
  const fs::path copy = trace_file(whole, 1, 2);
  std::string text = bytes_of(copy);
  const std::size_t digit = text.find_first_of("123456789", text.find('\n'));
  text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
  std::ofstream(copy, std::ios::binary) << text;
  const std::string two = refusal_of(with_whole, base / "refused" / "table.json");
  EXPECT_NE(two.find("two different traces of one cell"), std::string::npos) << two;
  EXPECT_NE(two.find(copy.string()), std::string::npos) << two;
  EXPECT_NE(two.find(trace_file(shards[2], 1, 2)), std::string::npos) << two;  // cell 5 = g1_r2 ran in shard 2
  EXPECT_FALSE(fs::exists(base / "refused" / "table.json"));

  // A trace written by another version of the scenario.
  const fs::path about = fs::path(trace_file(shards[0], 0, 0)).replace_extension(".json");
  nlohmann::json j = read_json_file(about.string());
  j["scenario_fingerprint"] = "0123456789abcdef";
  std::ofstream(about) << j.dump();
  const std::string stale = refusal_of(shards, base / "stale" / "table.json");
  EXPECT_NE(stale.find(about.string() + ": a trace of another version of study merged_traces"), std::string::npos)
      << stale;
  fs::remove_all(base);
}

}  // namespace
}  // namespace stobench
