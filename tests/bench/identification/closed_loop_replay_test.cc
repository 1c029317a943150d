// `stobench replay`: a log of a closed loop, written here from the EMPS benchmark's equations 6–7 coded
// afresh (not through plants/cascaded_position_drive.h) around a known joint, replays with zero error
// when simulated with that joint, so a sign, gain or filter slip in the drive fails it; a wrong
// inertia does not replay; and the bad inputs exit with code 2 naming the file, the column or the
// JSON path and the fix.

#include "bench/identification/closed_loop_replay.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/friction_joint.h"
#include "stobench/plants/truth_simulator.h"
#include "tests/support/run_command.h"
#include "tests/support/scratch_dir.h"
#include "tests/support/stobench_binary.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;
using testing::run_command;
using testing::shell_quote;

using testing::kStobenchBinary;
constexpr double kPeriod = 1e-3, kKp = 160.18, kKv = 243.45, kGtau = 35.15065188, kLimit = 10.0;
const ReplayModel kJoint{
    .label = "truth", .source = "test", .inertia = 95.0, .viscous = 200.0, .coulomb = 20.0, .offset = -3.0};

struct SyntheticLog {
  std::string csv;
  std::vector<double> velocity;  ///< the true velocity at each sample
};

/// 3 s of the loop at 1 kHz: the reference 0.05 (1 − cos π t) m (a reversal at 2 s, where the joint
/// sticks), a 1 cm jump at 2.5 s that saturates the drive, and 5 V pulses over [0.5, 1) s.
SyntheticLog synthetic_log(const std::string& comment) {
  const FrictionJoint<CoulombViscousFriction> joint{
      .inertia = kJoint.inertia,
      .offset = kJoint.offset,
      .joint_friction = {.coulomb = kJoint.coulomb, .viscous = kJoint.viscous}};
  TruthSimulator<FrictionJoint<CoulombViscousFriction>> truth(joint, {});
  truth.reset(0.0, Vec<1>(0.0), Vec<1>(0.0));
  std::ostringstream csv;
  csv.precision(17);
  csv << comment << "t [s], q [m], u [N], qg [m], pulses [N]\n";
  SyntheticLog log;
  double previous_q = 0.0, previous_filtered = 0.0;  // at rest before t = 0
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * kPeriod;
    const double qg = 0.05 * (1.0 - std::cos(std::numbers::pi * t)) + (t >= 2.5 ? 0.01 : 0.0);
    const double pulse = t >= 0.5 && t < 1.0 ? 5.0 : 0.0;
    const double q = truth.q()[0];
    const double filtered = 0.5 * q + 0.5 * previous_q;
    const double qdot_m = (filtered - previous_filtered) / kPeriod;
    const double vir = std::clamp(kKp * kKv * (qg - q) - kKv * qdot_m + pulse, -kLimit, kLimit);
    previous_q = q;
    previous_filtered = filtered;
    csv << t << ", " << q << ", " << kGtau * vir << ", " << qg << ", " << pulse << "\n";
    log.velocity.push_back(truth.qdot()[0]);
    truth.advance(kPeriod, Vec<1>(kGtau * vir));
  }
  log.csv = csv.str();
  return log;
}

const std::string kGains =
    "# {\"kp_per_s\": 160.18, \"kv_V_s_per_m\": 243.45, \"gtau_N_per_V\": 35.15065188, \"vir_limit_V\": 10}\n";

fs::path write_log(const fs::path& dir, const std::string& text) {
  const fs::path path = dir / "loop.csv";
  std::ofstream(path) << text;
  return path;
}

TEST(ClosedLoopReplay, ALogOfTheLoopReplaysWithZeroError) {
  const fs::path dir = testing::scratch_dir("stobench_replay", "zero");
  const SyntheticLog synthetic = synthetic_log(kGains);
  const ClosedLoopLog c = read_closed_loop_log(write_log(dir, synthetic.csv).string());
  ASSERT_EQ(c.reference.size(), 3001u);
  ASSERT_EQ(c.injected_voltage.size(), 3001u);
  EXPECT_EQ(c.drive.voltage_limit, kLimit);
  // The drive saturates after the jump: the log has forces at the limit.
  EXPECT_EQ(*std::max_element(c.log.u[0].begin(), c.log.u[0].end()), kGtau * kLimit);

  // Zero to rounding: the log's median step (the drive's period) may be 1e-3 to an ulp, so the replay
  // integrates over intervals an ulp off those of the log's loop.
  const ClosedLoopReplay r = replay_closed_loop(c, kJoint, synthetic.velocity);
  EXPECT_LT(r.position_relative_error, 1e-12);
  EXPECT_LT(r.velocity_relative_error, 1e-10);
  EXPECT_LT(r.force_relative_error, 1e-10);
  EXPECT_LT(drive_relative_error(c, 2), 1e-12);

  // A joint 1 % heavier does not replay it: the errors above are not zero by construction.
  ReplayModel heavier = kJoint;
  heavier.inertia *= 1.01;
  EXPECT_GT(replay_closed_loop(c, heavier, synthetic.velocity).position_relative_error, 1e-5);
}

TEST(ClosedLoopReplay, TheCommandWritesTheErrorsAndTheTrace) {
  const fs::path dir = testing::scratch_dir("stobench_replay", "command");
  const fs::path log = write_log(dir, synthetic_log(kGains).csv);
  const auto result = run_command(kStobenchBinary + " replay " + shell_quote(log.string()) +
                                  " --parameters truth=95,200,20,-3 --out " + shell_quote((dir / "out").string()));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["schema"], "stobench/replay/v1");
  EXPECT_TRUE(summary.contains("provenance"));
  const nlohmann::json& run = summary["runs"][0];
  // Not zero: the command starts the joint at the zero-phase velocity's first value (2.2e-5 m/s here, where
  // the log's loop started at rest), which moves the position by 1.6e-9 of itself.
  EXPECT_LT(run["position_relative_error"].get<double>(), 1e-8);
  EXPECT_LT(summary["drive_against_log"]["relative_error"].get<double>(), 1e-12);
  // Against the zero-phase reference, which rounds the reversal and the jump: small, not zero.
  EXPECT_LT(run["velocity_relative_error"].get<double>(), 0.05);
  EXPECT_TRUE(fs::exists(dir / "out" / "truth_trace.csv"));
}

TEST(ClosedLoopReplay, BadInputsNameThePlaceAndTheFix) {
  const fs::path dir = testing::scratch_dir("stobench_replay", "bad");
  const std::string good = synthetic_log(kGains).csv;
  const auto replay = [&](const std::string& text, const std::string& options) {
    return run_command(kStobenchBinary + " replay " + shell_quote(write_log(dir, text).string()) + " " + options +
                       " --out " + shell_quote((dir / "out").string()));
  };
  struct Case {
    std::string text, options, message;
  };
  std::string without_reference = good, without_limit = good;
  without_reference.replace(without_reference.find("qg [m]"), 6, "ref [m]");
  without_limit.replace(without_limit.find(", \"vir_limit_V\": 10"), 19, "");
  const std::vector<Case> cases = {
      {without_reference, "--parameters a=95,200,20,-3", "loop.csv: no column qg, the loop's reference position"},
      {good.substr(kGains.size()), "--parameters a=95,200,20,-3",
       "loop.csv: no leading comment with the drive's gains; a log of bench/datasets/emps.py carries them"},
      {without_limit, "--parameters a=95,200,20,-3", "loop.csv (its leading comment): $.vir_limit_V: missing"},
      {good, "", "no model to simulate; give --identification id.json"},
      {good, "--parameters a=95,200,20", "expected LABEL=M,Fv,Fc,c (four numbers"},
      {good, "--parameters a=95,200,x,-3", "'x' is not a number"},
      {good, "--parameters a=-95,200,20,-3", "joint.inertia must be a finite number > 0"},
      {good, "--parameters a=95,200,20,-3 --parameters a=96,200,20,-3", "two models are labelled a"},
  };
  for (const Case& c : cases) {
    const auto result = replay(c.text, c.options);
    EXPECT_EQ(result.exit_code, 2) << c.message << "\n" << result.output;
    EXPECT_NE(result.output.find(c.message), std::string::npos) << result.output;
  }
}

}  // namespace
}  // namespace stobench
