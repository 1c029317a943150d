// The identify and simulate-log commands through the command line, as a user runs them.

#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "tests/support/scratch_dir.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

void run_command(std::vector<std::string> args) {
  CLI::App app;
  add_identify_commands(app);
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments in reverse order
  app.parse(args);
}

fs::path scratch_dir(const std::string& name) { return stobench::testing::scratch_dir("stobench_identify", name); }

TEST(IdentifyCommand, EveryBadLogFailsWithItsLineAndWritesNoFile) {
  const fs::path dir = scratch_dir("bad");
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(STOBENCH_TEST_DATA_DIR) / "bad_logs")) {
    const fs::path out = dir / (entry.path().stem().string() + ".json");
    try {
      run_command({"identify", entry.path().string(), "--out", out.string()});
      ADD_FAILURE() << entry.path() << " was identified without an error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("line "), std::string::npos) << e.what();
    }
    EXPECT_TRUE(fs::is_empty(dir)) << entry.path() << " left a file behind";
    ++checked;
  }
  EXPECT_GE(checked, 17);  // the whole corpus of tests/data/bad_logs was found
}

TEST(IdentifyCommand, SimulatedLogGivesParametersFPlusGainsAndProvenance) {
  const fs::path dir = scratch_dir("good");
  const std::string log = (dir / "log.csv").string(), out = (dir / "id.json").string();
  run_command({"simulate-log", "pendulum", "--duration", "4", "--noise", "1e-4", "--seed", "5", "--out", log});
  run_command({"identify", log, "--gravity", "--inertia", "0.1", "--out", out});
  std::ifstream in(out);
  const nlohmann::json doc = nlohmann::json::parse(in);
  EXPECT_EQ(doc["schema"], "stobench/identification/v1");
  EXPECT_TRUE(doc["provenance"].contains("git_commit"));
  const nlohmann::json& joint = doc["results"]["joints"][0];
  // The paper's pendulum has Fc = 0.25 N m; σ = 1e-4 rad gives standard errors ~1e-4 N m, so
  // 1 % is many standard errors wide.
  EXPECT_NEAR(joint["parameters"]["coulomb"]["value"].get<double>(), 0.25, 0.0025);
  EXPECT_GT(joint["parameters"]["coulomb"]["standard_error"].get<double>(), 0.0);
  // The law is the pendulum's: the sandwich is of the classical one's size (within a factor 2,
  // as in tests/identification/model_mismatch_test.cc), from more than one cluster.
  EXPECT_NEAR(joint["parameters"]["coulomb"]["robust_standard_error"].get<double>() /
                  joint["parameters"]["coulomb"]["standard_error"].get<double>(),
              1.0, 0.5);
  EXPECT_GE(joint["robust_covariance"]["clusters"].get<long>(), 2);
  // The chosen law and the other one, fitted in the same run.
  ASSERT_EQ(joint["adequacy"]["laws"].size(), 2u);
  EXPECT_EQ(joint["adequacy"]["laws"][0]["model"], "coulomb_viscous");
  EXPECT_EQ(joint["adequacy"]["laws"][1]["model"], "stribeck");
  EXPECT_TRUE(joint["adequacy"]["whiteness"].contains("p_value"));
  EXPECT_TRUE(doc["results"]["warnings"].is_array());
  EXPECT_TRUE(joint["gains"][0]["condition5"]["satisfied"].get<bool>());
  EXPECT_FALSE(joint["solver_stages"].empty());
  EXPECT_TRUE(joint["estimate_converged"].get<bool>());
  EXPECT_TRUE(fs::exists(dir / "id_fit.csv"));
}

/// The first cell of each data row of a CSV file (comment lines and the header skipped).
std::vector<double> first_column(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.starts_with("#")) {
  }
  std::vector<double> t;
  while (std::getline(in, line)) t.push_back(std::stod(line.substr(0, line.find(','))));
  return t;
}

TEST(IdentifyCommand, TheFitTraceOfALongLogIsStridedToItsRowLimit) {
  const fs::path dir = scratch_dir("stride");
  const std::string log = (dir / "log.csv").string(), out = (dir / "id.json").string();
  run_command({"simulate-log", "pendulum", "--duration", "4", "--noise", "1e-4", "--seed", "5", "--out", log});
  const std::vector<double> t = first_column(log);
  // The stride is all this test is about: no second law fitted.
  run_command(
      {"identify", log, "--gravity", "--inertia", "0.1", "--out", out, "--fit-csv-rows", "0", "--no-law-comparison"});
  // The fit trace prints 12 significant digits: t <= 4 s to within 1e-11 s, far below the step.
  constexpr double kPrinted = 1e-11;
  const std::vector<double> every = first_column(dir / "id_fit.csv");  // 0: every sample
  ASSERT_EQ(every.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(every[i], t[i], kPrinted) << i;
  // At most 1000 rows: every k-th sample from the first, k = ceil(n / 1000).
  run_command({"identify", log, "--gravity", "--inertia", "0.1", "--out", out, "--fit-csv-rows", "1000",
               "--no-law-comparison"});
  const std::vector<double> strided = first_column(dir / "id_fit.csv");
  const std::size_t k = (t.size() + 999) / 1000;
  ASSERT_GT(k, 1u) << "the log is too short to need a stride";
  ASSERT_EQ(strided.size(), (t.size() + k - 1) / k);
  EXPECT_LE(strided.size(), 1000u);
  for (std::size_t i = 0; i < strided.size(); ++i) EXPECT_NEAR(strided[i], t[i * k], kPrinted) << i;
}

TEST(IdentifyCommand, AnEstimateFromASolveAtItsIterationCapFailsUnlessAccepted) {
  const fs::path dir = scratch_dir("cap");
  const std::string log = (dir / "log.csv").string(), out = (dir / "id.json").string();
  run_command({"simulate-log", "pendulum", "--duration", "4", "--noise", "1e-4", "--seed", "5", "--out", log});
  // Plain least squares from J = 0.1 (the truth is 0.05): no solve reaches its tolerance in
  // one iteration, so the estimate's own solve is capped.
  const std::vector<std::string> capped = {"identify",         log, "--gravity", "--inertia", "0.1", "--loss", "none",
                                           "--max-iterations", "1", "--out",     out};
  try {
    run_command(capped);
    ADD_FAILURE() << "a capped solve passed";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("joint(s) 0 comes from a solve that did not converge"), std::string::npos) << message;
    EXPECT_NE(message.find("--max-iterations (now 1)"), std::string::npos) << message;
  }
  // The files are written all the same, and say so.
  std::ifstream in(out);
  const nlohmann::json doc = nlohmann::json::parse(in);
  const nlohmann::json& joint = doc["results"]["joints"][0];
  EXPECT_FALSE(joint["estimate_converged"].get<bool>());
  EXPECT_EQ(joint["estimate_stage"], joint["solver_stages"].back()["name"]);
  EXPECT_FALSE(joint["solver_stages"].back()["converged"].get<bool>());
  EXPECT_EQ(doc["results"]["options"]["max_iterations"], 1);

  std::vector<std::string> accepted = capped;
  accepted.push_back("--accept-no-convergence");
  EXPECT_NO_THROW(run_command(accepted));
}

}  // namespace
}  // namespace stobench
