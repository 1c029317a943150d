// `stobench estimate` on a recorded log: a log simulated from a scenario, with its true velocity,
// gives through `estimate --scenario` exactly the velocity errors `run` computes for that
// scenario's first replicate (the same samples, through a CSV file, fed to estimators built by the
// same code); the identification's offset reaches the estimators; the reference metrics on
// signals whose lag and total variation are known; and the bad inputs, each exiting with code 2
// and a message naming the place and the fix.

#include "bench/identification/log_estimation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "bench/study/scenario.h"
#include "tests/support/run_command.h"
#include "tests/support/scratch_dir.h"
#include "tests/support/stobench_binary.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;
using testing::run_command;
using testing::shell_quote;

using testing::kStobenchBinary;

fs::path scratch_dir(const std::string& name) { return stobench::testing::scratch_dir("stobench_estimate", name); }

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(std::ifstream(path)); }

/// The paper's example (every estimator, the pendulum under the twisting controller) sampled at
/// 0.1 ms for 1.5 s with 1e-5 rad of Gaussian noise, one estimator started at the measurement: a
/// case where the estimators converge, chatter and differ.
nlohmann::json noisy_paper_example() {
  nlohmann::json s =
      nlohmann::json::parse(std::ifstream(fs::path(STOBENCH_SOURCE_DIR) / "bench/scenarios/paper_example.json"));
  s["sampling"]["delta"] = 1e-4;
  s["measurement"] = {{"noise", {{"kind", "gaussian"}, {"std", 1e-5}}}};
  s["seeds"] = {{"base", 3}, {"count", 1}};
  s["estimators"][1]["initial_estimate"] = "measured";
  // The noise differentiated at 0.1 ms is of order 0.1 rad/s.
  s["metrics"]["velocity_band"] = 0.2;
  return s;
}

/// The velocity errors run reports for one estimator are those of estimate, to the bit: both feed
/// the same doubles (the CSV's 17 significant digits read back exactly) to the same estimator code.
void expect_same_velocity_errors(const EstimatorOutcome& run, const nlohmann::json& estimate) {
  SCOPED_TRACE(run.label);
  ASSERT_FALSE(run.diverged);
  const nlohmann::json& v = estimate["velocity"];
  ASSERT_TRUE(run.velocity.convergence_time.has_value()) << "the case should converge";
  EXPECT_EQ(v["convergence_time"].get<double>(), *run.velocity.convergence_time);
  EXPECT_EQ(v["peak"].get<double>(), run.velocity.peak);
  EXPECT_EQ(v["max_after_convergence"].get<double>(), run.velocity.max_after_convergence);
  EXPECT_EQ(v["rms_after_convergence"].get<double>(), run.velocity.rms_after_convergence);
  EXPECT_EQ(estimate["chattering_after_convergence"].get<double>(), run.chattering);
  EXPECT_EQ(estimate["steps"].get<long>(), run.steps);
}

TEST(LogEstimation, ASimulatedLogGivesThroughEstimateTheVelocityErrorsOfRun) {
  const fs::path dir = scratch_dir("same_as_run");
  const nlohmann::json document = noisy_paper_example();
  const fs::path scenario_file = dir / "noisy_paper_example.json", log = dir / "log.csv", out = dir / "est";
  write_text(scenario_file, document.dump(2));
  const auto sim = run_command(kStobenchBinary + " simulate-log " + shell_quote(scenario_file) +
                               " --with-velocity --out " + shell_quote(log));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto est = run_command(kStobenchBinary + " estimate " + shell_quote(log) + " --scenario " +
                               shell_quote(scenario_file) + " --out " + shell_quote(out));
  ASSERT_EQ(est.exit_code, 0) << est.output;

  // What `run` computes for the scenario's first replicate (the cell every study runs first).
  const Scenario scenario = parse_scenario(document, "noisy_paper_example.json");
  const CaseSpec c = parse_case(scenario.grid.front().scenario, "noisy_paper_example.json: $");
  const CellResult cell = run_cell(c, 0, 0, replicate_seed(scenario.base_seed, 0));

  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["reference"]["kind"], "log");
  const nlohmann::json& estimators = summary["estimators"];
  ASSERT_EQ(estimators.size(), cell.estimators.size());
  for (std::size_t i = 0; i < estimators.size(); ++i) {
    EXPECT_EQ(estimators[i]["label"], cell.estimators[i].label);
    expect_same_velocity_errors(cell.estimators[i], estimators[i]);
    EXPECT_TRUE(fs::exists(out / estimators[i]["trace"].get<std::string>()));
  }
  // A subset, by label, in the order asked.
  const auto subset =
      run_command(kStobenchBinary + " estimate " + shell_quote(log) + " --scenario " + shell_quote(scenario_file) +
                  " --estimators levant,luenberger --out " + shell_quote(dir / "subset"));
  ASSERT_EQ(subset.exit_code, 0) << subset.output;
  const nlohmann::json two = read_json(dir / "subset" / "summary.json")["estimators"];
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two[0]["label"], "levant");
  EXPECT_EQ(two[1]["label"], "luenberger");
  EXPECT_EQ(two[1]["velocity"], estimators[1]["velocity"]);
  fs::remove_all(dir);
}

/// A log of t_k = k h with the given velocity signal as qdot and its integral as q.
MotionLog log_of(const std::vector<double>& v, double h) {
  MotionLog log;
  log.step = h;
  log.q.assign(1, {});
  log.u.assign(1, {});
  log.qdot.assign(1, v);
  double q = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    log.t.push_back(static_cast<double>(k) * h);
    log.q[0].push_back(q);
    log.u[0].push_back(0.0);
    q += v[k] * h;
  }
  return log;
}

TEST(LogEstimation, ReferenceMetricsOfADelayedAndOfANoisyEstimate) {
  // A Kalman filter fed a sine sees it late; the metrics are checked against what the trace
  // itself gives: the lag that best aligns the estimate with the reference, within a sample.
  const double h = 1e-3;
  std::vector<double> v;
  for (int k = 0; k < 4000; ++k) v.push_back(std::sin(2 * M_PI * 2.0 * k * h));
  const MotionLog log = log_of(v, h);
  nlohmann::json scenario = noisy_paper_example();
  scenario["plant"] = {{"type", "mass_spring"}, {"mass", 1.0}, {"stiffness", 0.0}};
  scenario["sampling"] = {{"delta", h}, {"duration", 4.0}};
  scenario["initial_state"] = {{"q", {0.0}}, {"qdot", {0.0}}};
  scenario["estimators"] = {{{"name", "kalman"}, {"params", {{"noise_density", 1.0}, {"measurement_variance", 1e-4}}}}};
  const Scenario s = parse_scenario(scenario, "sine");
  const CaseSpec c = parse_case(s.grid.front().scenario, "sine: $");
  LogEstimationOptions o;
  o.window = std::pair{1.0, 3.5};
  const std::vector<LogEstimatorRun> runs = estimate_on_log(c, log, &log.qdot, o);
  ASSERT_EQ(runs.size(), 1u);
  ASSERT_TRUE(runs[0].reference.has_value());
  const ReferenceMetrics& m = *runs[0].reference;
  // The lag: shifting the estimate back by it leaves a smaller error than by one sample more or less.
  const auto shifted_rms = [&](double lag) {
    const long s = std::lround(lag / h);
    double sum = 0.0;
    int count = 0;
    for (long k = 1000; k < 3500; ++k) {
      sum += std::pow(runs[0].qdot_hat[0][static_cast<std::size_t>(k + s)] - v[static_cast<std::size_t>(k)], 2);
      ++count;
    }
    return std::sqrt(sum / count);
  };
  EXPECT_GT(m.lag, 0.0) << "a causal filter is late";
  EXPECT_LT(shifted_rms(m.lag), shifted_rms(m.lag + h));
  EXPECT_LT(shifted_rms(m.lag), shifted_rms(m.lag - h));
  EXPECT_LT(shifted_rms(m.lag), 0.5 * m.rms) << "removing the lag removes most of the error";
  EXPECT_EQ(m.window_start, 1.0);
  EXPECT_EQ(m.window_end, 3.5);
  // The chattering of a smooth estimate of a sine is close to 1; the max is at least the RMS.
  EXPECT_NEAR(m.chattering, 1.0, 0.05);
  EXPECT_GE(m.max, m.rms);
}

TEST(LogEstimation, TheIdentifiedOffsetIsAKnownForce) {
  // A block of J = 2 pushed by u = c + 2 q̈ with c = 0.5: with the offset removed, a Luenberger
  // observer that knows the whole model (here J; no friction) tracks it; its error comes from the
  // start only. Without it, the constant c / J = 0.25 is an unknown acceleration left in the error.
  const double h = 1e-3;
  MotionLog log;
  log.step = h;
  log.q.assign(1, {});
  log.u.assign(1, {});
  for (int k = 0; k < 3000; ++k) {
    const double t = k * h;
    log.t.push_back(t);
    log.q[0].push_back(std::sin(t));
    log.u[0].push_back(0.5 + 2.0 * -std::sin(t));
  }
  log.qdot.assign(1, {});
  for (double t : log.t) log.qdot[0].push_back(std::cos(t));
  nlohmann::json scenario = noisy_paper_example();
  scenario["plant"] = {
      {"type", "mass_spring"}, {"mass", 2.0}, {"stiffness", 0.0}, {"friction", {{"coulomb", 0.0}, {"viscous", 0.0}}}};
  scenario["sampling"] = {{"delta", h}, {"duration", 3.0}};
  scenario["initial_state"] = {{"q", {0.0}}, {"qdot", {1.0}}};
  scenario["estimators"] = {{{"name", "luenberger"}, {"params", {{"omega_n", 20.0}, {"zeta", 0.7}}}}};
  const Scenario s = parse_scenario(scenario, "offset");
  const CaseSpec c = parse_case(s.grid.front().scenario, "offset: $");
  LogEstimationOptions o;
  o.window = std::pair{1.0, 3.0};
  const double without = estimate_on_log(c, log, &log.qdot, o).front().reference->rms;
  o.input_offset = {0.5};
  const double with = estimate_on_log(c, log, &log.qdot, o).front().reference->rms;
  // Luenberger's steady error for a constant unknown acceleration a is 2ζa/ωn = 0.0175 in velocity.
  EXPECT_NEAR(without, 2 * 0.7 * 0.25 / 20.0, 0.002);
  EXPECT_LT(with, 0.1 * without);
}

/// `estimate ARGS` exits with code 2 and the message holds every fragment; no summary is written.
void expect_rejected(const fs::path& dir, const std::string& args, const std::vector<std::string>& fragments) {
  const auto r = run_command(kStobenchBinary + " estimate " + args + " --out " + shell_quote(dir / "rejected"));
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  for (const std::string& f : fragments) EXPECT_NE(r.output.find(f), std::string::npos) << args << "\n" << r.output;
  EXPECT_FALSE(fs::exists(dir / "rejected" / "summary.json")) << args;
}

TEST(LogEstimation, BadLogsUnknownEstimatorsAndMissingGainsAreRefusedByName) {
  const fs::path dir = scratch_dir("rejected");
  const fs::path log = dir / "log.csv", gap = dir / "gap.csv", scenario = dir / "s.json";
  write_text(log, "t,q,u\n0,0,0\n0.001,0,0\n0.002,0,0\n0.003,0,0\n");
  write_text(gap, "t,q,u\n0,0,0\n0.001,0,0\n0.005,0,0\n0.006,0,0\n");
  nlohmann::json s = noisy_paper_example();
  s["sampling"] = {{"delta", 1e-3}, {"duration", 0.003}};
  write_text(scenario, s.dump());
  expect_rejected(dir, shell_quote(gap) + " --scenario " + shell_quote(scenario), {"gap.csv", "line 4"});
  expect_rejected(dir, shell_quote(log) + " --estimators luenberger,kalmann", {"unknown estimator \"kalmann\""});
  expect_rejected(dir, shell_quote(log) + " --estimators luenberger", {"no gains for luenberger", "--identification"});
  expect_rejected(dir, shell_quote(log) + " --scenario " + shell_quote(scenario) + " --estimators levnt",
                  {"no estimator labelled \"levnt\"", "did you mean \"levant\""});
  expect_rejected(dir, shell_quote(log) + " --scenario " + shell_quote(scenario) + " --reference log",
                  {"no qdot column", "--reference zero_phase"});
  nlohmann::json escaping = s;
  escaping["estimators"][0]["label"] = "../outside";
  write_text(dir / "escaping.json", escaping.dump());
  expect_rejected(dir, shell_quote(log) + " --scenario " + shell_quote(dir / "escaping.json"),
                  {"$.estimators[0].label", "cannot name a trace file"});
  EXPECT_FALSE(fs::exists(dir / "outside_trace.csv"));
  s["sampling"]["delta"] = 1e-4;
  write_text(scenario, s.dump());
  expect_rejected(dir, shell_quote(log) + " --scenario " + shell_quote(scenario), {"median step", "sampling.delta"});
  const fs::path id = dir / "id.json";
  write_text(id, R"({"schema": "stobench/identification/v1", "results": {"options": {"k_sigma": 3, "q": 0.5},
      "joints": [{"parameters": {"coulomb": {"value": 1}, "viscous": {"value": 1}}}]}})");
  expect_rejected(dir, shell_quote(log) + " --estimators luenberger --identification " + shell_quote(id),
                  {"id.json: $.results.joints[0].parameters.inertia", "missing"});
  // Without a velocity column and without a reference asked for: the traces only, and it says so.
  s["sampling"]["delta"] = 1e-3;
  write_text(scenario, s.dump());
  const auto none = run_command(kStobenchBinary + " estimate " + shell_quote(log) + " --scenario " +
                                shell_quote(scenario) + " --estimators luenberger --out " + shell_quote(dir / "none"));
  ASSERT_EQ(none.exit_code, 0) << none.output;
  EXPECT_NE(none.output.find("has no velocity column: no errors can be computed"), std::string::npos) << none.output;
  const nlohmann::json summary = read_json(dir / "none" / "summary.json");
  EXPECT_EQ(summary["reference"]["kind"], "none");
  EXPECT_FALSE(summary["estimators"][0].contains("velocity"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stobench
