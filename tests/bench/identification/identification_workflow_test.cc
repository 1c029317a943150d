// The whole workflow through the command line, as a user runs it: a log simulated from a
// scenario, identified, and the identification file given to `stobench run` as the observer's
// gains and model; then the malformed and mismatched files and scenarios, each exiting with
// code 2, a message naming the file and the JSON path, and no output.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_command.h"
#include "tests/support/scratch_dir.h"
#include "tests/support/stobench_binary.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;
using testing::run_command;
using testing::shell_quote;

using testing::kStobenchBinary;

fs::path scratch_dir(const std::string& name) { return stobench::testing::scratch_dir("stobench_id_workflow", name); }

void write_json(const fs::path& path, const nlohmann::json& j) { std::ofstream(path) << j.dump(2); }

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(std::ifstream(path)); }

/// A block of inertia 0.5 with Stribeck friction (Fs 0.4 > Fc 0.25: it sticks and breaks away)
/// driven by a Schroeder multisine of 1 N m RMS; the observers' placeholders are replaced by the
/// identification.
nlohmann::json stribeck_block_scenario() {
  return nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1",
    "name": "identified_block",
    "plant": {"type": "mass_spring", "mass": 0.5, "stiffness": 0,
              "friction": {"law": "stribeck", "coulomb": 0.25, "static_friction": 0.4,
                           "stribeck_velocity": 0.2, "viscous": 0.2}},
    "initial_state": {"q": [0], "qdot": [0]},
    "controller": {"type": "multisine", "amplitudes": [0.57735, 0.57735, 0.57735, 0.57735, 0.57735, 0.57735],
                   "frequencies": [0.25, 0.5, 0.75, 1.0, 1.25, 1.5]},
    "sampling": {"delta": 1e-3, "duration": 10},
    "measurement": {"noise": {"kind": "gaussian", "std": 1e-4}, "quantization": {"resolution": 1e-4}},
    "seeds": {"base": 7, "count": 1},
    "estimators": [{"name": "super_twisting", "label": "sto_id", "params": {"alpha": 1, "lambda": 1}}]
  })");
}

TEST(IdentificationWorkflow, LogIdentifyRunTheObserverConvergesWithTheIdentifiedGainsAndModel) {
  const fs::path dir = scratch_dir("ok");
  const fs::path scenario = dir / "block.json", log = dir / "log.csv", id = dir / "id.json";
  write_json(scenario, stribeck_block_scenario());
  const auto sim =
      run_command(kStobenchBinary + " simulate-log " + shell_quote(scenario) + " --out " + shell_quote(log));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto fit =
      run_command(kStobenchBinary + " identify " + shell_quote(log) + " --model stribeck --out " + shell_quote(id));
  ASSERT_EQ(fit.exit_code, 0) << fit.output;

  // The observer's run: the same block and input, noise-free (the setting of the paper's
  // Theorems 1 and 2), for 4 s, sampled every 0.1 ms and every 0.01 ms.
  nlohmann::json study = stribeck_block_scenario();
  study["sampling"] = {{"delta", 1e-4}, {"duration", 4.0}};
  study["sweep"] = {{"sampling.delta", {1e-4, 1e-5}}};
  // 1.2 % of the largest speed (1.65 rad/s): the stick-slip events (q̈ jumps by up to Fs/J)
  // kick the discrete observer by tens of δ·α.
  study["metrics"] = {{"velocity_band", 0.02}, {"position_band", 1e-4}};
  study.erase("measurement");
  const fs::path study_file = dir / "study.json";
  write_json(study_file, study);
  const auto run = run_command(kStobenchBinary + " run " + shell_quote(study_file) + " --identification " +
                               shell_quote(id.string() + "=sto_id") + " --quiet --out " + shell_quote(dir / "out"));
  ASSERT_EQ(run.exit_code, 0) << run.output;

  // The study ran with the file's condition-(5) gains and its identified model.
  const nlohmann::json file = read_json(id)["results"]["joints"][0];
  const nlohmann::json ran = read_json(dir / "out" / "identified_block" / "scenario.json");
  const nlohmann::json& sto = ran["estimators"][0];
  EXPECT_EQ(sto["params"]["alpha"], file["gains"][0]["alpha"]);
  EXPECT_EQ(sto["params"]["lambda"], file["gains"][0]["lambda"]);
  EXPECT_EQ(sto["model"]["mismatch"]["friction"]["viscous"], file["parameters"]["viscous"]["value"]);
  EXPECT_EQ(sto["model"]["mismatch"]["inertia"], file["parameters"]["inertia"]["value"]);
  EXPECT_EQ(ran["identification"][0]["condition5_margin"], file["gains"][0]["condition5"]["margin"]);

  // Converged (Theorem 1: the injection dominates every unknown term bounded by f+) at both δ:
  // the velocity error enters the band and stays there for the last 10 % of the run at least;
  // and Theorem 2: once converged |e2| <= γ2 δ, first order, so a tenth of δ gives about a tenth
  // of the largest error (band [1/20, 1/5], as friction_identification_test.cc).
  const nlohmann::json table = read_json(dir / "out" / "identified_block" / "table.json");
  ASSERT_EQ(table["rows"].size(), 2u);
  double max_error[2] = {0.0, 0.0};
  for (int g = 0; g < 2; ++g) {
    const nlohmann::json& row = table["rows"][g];
    EXPECT_EQ(row["estimator"], "sto_id");
    ASSERT_EQ(row["converged_fraction"], 1.0) << row.dump(1);
    max_error[g] = row["velocity"]["max_after_convergence"]["median"].get<double>();
  }
  RecordProperty("velocity_error_after_convergence",
                 std::to_string(max_error[0]) + " at 1e-4, " + std::to_string(max_error[1]) + " at 1e-5");
  EXPECT_GT(max_error[1] / max_error[0], 0.05);
  EXPECT_LT(max_error[1] / max_error[0], 0.2);
  fs::remove_all(dir);
}

/// Runs `run SCENARIO --identification ID` and expects exit code 2 with the fragment in the
/// message, and no study directory.
void expect_rejected(const fs::path& dir, const fs::path& scenario, const std::string& identification,
                     const std::string& fragment) {
  const auto r = run_command(kStobenchBinary + " run " + shell_quote(scenario) + " --identification " +
                             shell_quote(identification) + " --quiet --out " + shell_quote(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << identification << "\n" << r.output;
  EXPECT_NE(r.output.find(fragment), std::string::npos) << identification << "\n" << r.output;
  EXPECT_FALSE(fs::exists(dir / "out")) << identification << ": a study was started";
}

TEST(IdentificationWorkflow, MalformedAndMismatchedIdentificationFilesExitTwoNamingFileAndPath) {
  const fs::path dir = scratch_dir("bad");
  const fs::path scenario = dir / "block.json", log = dir / "log.csv", id = dir / "id.json";
  nlohmann::json short_scenario = stribeck_block_scenario();
  short_scenario["sampling"]["duration"] = 3.0;
  write_json(scenario, short_scenario);
  ASSERT_EQ(
      run_command(kStobenchBinary + " simulate-log " + shell_quote(scenario) + " --out " + shell_quote(log)).exit_code,
      0);
  ASSERT_EQ(
      run_command(kStobenchBinary + " identify " + shell_quote(log) + " --no-law-comparison --out " + shell_quote(id))
          .exit_code,
      0);
  const nlohmann::json good = read_json(id);

  std::ofstream(dir / "not_json.json") << "{\"schema\": ";
  expect_rejected(dir, scenario, (dir / "not_json.json").string(), "not_json.json: $.schema: not valid JSON");
  expect_rejected(dir, scenario, (dir / "missing.json").string(), "missing.json: cannot open the file");

  nlohmann::json wrong_schema = good;
  wrong_schema["schema"] = "stobench/identification/v0";
  write_json(dir / "schema.json", wrong_schema);
  expect_rejected(dir, scenario, (dir / "schema.json").string(),
                  "schema.json: $.schema: expected \"stobench/identification/v1\"");

  nlohmann::json two_joints = good;
  two_joints["results"]["joints"].push_back(good["results"]["joints"][0]);
  write_json(dir / "two.json", two_joints);
  expect_rejected(
      dir, scenario, (dir / "two.json").string(),
      "two.json: $.results.joints: 2 joint(s) identified, but the plant of " + scenario.string() + " has 1");

  nlohmann::json no_inertia = good;
  no_inertia["results"]["joints"][0]["parameters"].erase("inertia");
  write_json(dir / "no_inertia.json", no_inertia);
  expect_rejected(dir, scenario, (dir / "no_inertia.json").string(),
                  "no_inertia.json: $.results.joints[0].parameters.inertia: missing");

  expect_rejected(dir, scenario, id.string() + "=nope", "has no estimator labelled \"nope\"");
  expect_rejected(dir, scenario, id.string() + "=sto_id:guess", "unknown rule \"guess\"");
  fs::remove_all(dir);
}

TEST(IdentificationWorkflow, BadScenarioForSimulateLogExitsTwoNamingThePathAndWritesNoLog) {
  const fs::path dir = scratch_dir("bad_scenario");
  nlohmann::json typo = stribeck_block_scenario();
  typo["sampling"]["durration"] = 3.0;
  write_json(dir / "typo.json", typo);
  const fs::path log = dir / "log.csv";
  auto r =
      run_command(kStobenchBinary + " simulate-log " + shell_quote(dir / "typo.json") + " --out " + shell_quote(log));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("typo.json: $.sampling.durration: unknown key \"durration\""), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(log));

  write_json(dir / "valid.json", stribeck_block_scenario());
  r = run_command(kStobenchBinary + " simulate-log " + shell_quote(dir / "valid.json") + " --noise -1 --out " +
                  shell_quote(log));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("$.measurement.noise.std"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(log));

  r = run_command(kStobenchBinary + " simulate-log nonsense --out " + shell_quote(log));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("\"nonsense\" is neither a scenario file nor a built-in name (pendulum, stribeck_joint)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(log));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stobench
