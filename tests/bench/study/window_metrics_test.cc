// metrics.window [t0, t1]: the RMS and max of e1 and e2 over a fixed window, defined whether or not a
// run converges, in the cells, the rows and the rendered tables; and the warning of a row that
// converged in 0 % of its runs.

#include <gtest/gtest.h>

#include <cmath>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/result_table.h"
#include "bench/study/scenario.h"
#include "bench/study/table_report.h"
#include "tests/bench/study/first_estimator_outcome.h"
#include "tests/bench/study/scenario_error.h"

namespace stobench {
namespace {

nlohmann::json pendulum_with_window(double t0, double t1) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "window",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.7853981633974483], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-4, "duration": 0.5},
    "estimators": [{"name": "super_twisting", "params": {"alpha": 20, "lambda": 17}}]
  })");
  j["metrics"] = {{"window", {t0, t1}}};
  return j;
}

TEST(WindowMetrics, AgreeWithThePeakAndWithTheMetricsAfterConvergence) {
  // Over the whole run (the paper's 1.5 s) the window's max is the peak, sample for sample.
  auto window = [](double t0, double t1) {
    nlohmann::json j = pendulum_with_window(t0, t1);
    j["sampling"]["duration"] = 1.5;
    j["metrics"]["velocity_band"] = 0.1;  // the chattering of the explicit scheme at δ = 1e-4 is above 5e-3
    return j;
  };
  const EstimatorOutcome whole = testing::first_estimator_outcome(window(0.0, 1.5));
  ASSERT_TRUE(whole.velocity_in_window && whole.position_in_window);
  EXPECT_EQ(whole.velocity_in_window->max, whole.velocity.peak);
  EXPECT_EQ(whole.position_in_window->max, whole.position.peak);
  // From the convergence time to the end the window holds the samples "after convergence": the
  // same RMS (to rounding of the sums, 1e-12 relative) and the same max.
  ASSERT_TRUE(whole.velocity.convergence_time.has_value());
  const EstimatorOutcome after = testing::first_estimator_outcome(window(*whole.velocity.convergence_time, 1.5));
  EXPECT_NEAR(after.velocity_in_window->rms, after.velocity.rms_after_convergence,
              1e-12 * after.velocity.rms_after_convergence);
  EXPECT_EQ(after.velocity_in_window->max, after.velocity.max_after_convergence);
  // A window before convergence holds larger errors than the run after it.
  const EstimatorOutcome early = testing::first_estimator_outcome(window(0.0, 0.5 * *whole.velocity.convergence_time));
  EXPECT_GT(early.velocity_in_window->rms, 10 * after.velocity.rms_after_convergence);
}

TEST(WindowMetrics, ANoisyRowThatNeverConvergesHasWindowErrorsAndAWarningNamingItsBand) {
  // σ = 1e-3 rad differentiated at δ = 1e-4 s gives velocity errors far above the default 5e-3 rad/s band.
  nlohmann::json j = pendulum_with_window(0.25, 0.5);
  j["measurement"] = {{"noise", {{"kind", "gaussian"}, {"std", 1e-3}}}};
  j["units"] = {{"position", "rad"}};
  j["seeds"] = {{"base", 1}, {"count", 2}};
  const Scenario s = parse_scenario(j, "inline");
  const CaseSpec c = parse_case(s.grid[0].scenario, "inline");
  const std::vector<CellResult> cells = {run_cell(c, 0, 0, replicate_seed(1, 0)),
                                         run_cell(c, 0, 1, replicate_seed(1, 1))};
  const nlohmann::json table = parse_table(build_table(s, cells, nlohmann::json::object()).dump(), "inline");
  const nlohmann::json& row = table.at("rows").at(0);
  EXPECT_EQ(row.at("converged_fraction"), 0.0);
  EXPECT_TRUE(row.at("velocity").at("rms_after_convergence").at("median").is_null());
  // The window's errors are there, and are those of the cells (median of two = their mean).
  const double rms0 = cells[0].estimators[0].velocity_in_window->rms,
               rms1 = cells[1].estimators[0].velocity_in_window->rms;
  EXPECT_GT(rms0, 5e-3);
  EXPECT_DOUBLE_EQ(row.at("velocity").at("rms_in_window").at("median").get<double>(), (rms0 + rms1) / 2);
  const std::string markdown = render_table(table, "markdown");
  EXPECT_NE(markdown.find("> **Warning:** super_twisting (grid point 0) converged in 0 % of 2 runs"), std::string::npos)
      << markdown;
  EXPECT_NE(markdown.find("the velocity band 0.005 rad/s"), std::string::npos) << markdown;
  EXPECT_NE(markdown.find("RMS e2 win [rad/s]"), std::string::npos) << markdown;
  EXPECT_NE(render_table(table, "csv").find("rms_e2_window_median [rad/s]"), std::string::npos);
  // A band at the noise's scale converges, and the warning goes.
  j["metrics"]["velocity_band"] = 1.0;
  const Scenario wide = parse_scenario(j, "inline");
  const CaseSpec wide_case = parse_case(wide.grid[0].scenario, "inline");
  const nlohmann::json converged = build_table(wide, {run_cell(wide_case, 0, 0, 1), run_cell(wide_case, 0, 1, 2)}, {});
  EXPECT_EQ(converged.at("rows").at(0).at("converged_fraction"), 1.0);
  EXPECT_EQ(render_table(converged, "markdown").find("Warning"), std::string::npos);
}

TEST(WindowMetrics, BadWindowsAreRefusedWithTheirPath) {
  auto message = [](const nlohmann::json& window) {
    nlohmann::json j = pendulum_with_window(0, 0.5);
    j["metrics"]["window"] = window;
    return testing::scenario_error(j);
  };
  const std::string expected = "$.metrics.window: expected [t0, t1] with 0 <= t0 < t1 <= the duration 0.5";
  EXPECT_NE(message({0.3, 0.1}).find(expected), std::string::npos);
  EXPECT_NE(message({0.1, 0.6}).find(expected), std::string::npos);
  EXPECT_NE(message({-0.1, 0.2}).find(expected), std::string::npos);
  EXPECT_NE(message({0.1}).find("$.metrics.window: expected an array of 2 numbers, got 1 elements"), std::string::npos);
  EXPECT_NE(message({0.1, "end"}).find("$.metrics.window[1]"), std::string::npos);
}

}  // namespace
}  // namespace stobench
