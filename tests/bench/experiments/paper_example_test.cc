// The paper's example (Section 4) reproduced: Theorem 1's finite-time convergence, Theorem 2's
// accuracy orders, and the shape of Fig. 2.

#include "bench/experiments/paper_example.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "bench/experiments/theorem2_sweep.h"
#include "bench/study/case_spec.h"
#include "bench/study/cell_files.h"
#include "bench/study/cell_runner.h"

namespace stobench {
namespace {

struct Errors {
  double max_e1_after = 0, max_e2_after = 0, min_signed_e2 = 0;
};

Errors errors_after(const PaperExampleRun& run, double t_from) {
  Errors e;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    const double e1 = run.truth[k].q[0] - run.estimate[k].q[0];
    const double e2 = run.truth[k].qdot[0] - run.estimate[k].qdot[0];
    e.min_signed_e2 = std::min(e.min_signed_e2, e2);
    if (run.t[k] >= t_from) {
      e.max_e1_after = std::max(e.max_e1_after, std::abs(e1));
      e.max_e2_after = std::max(e.max_e2_after, std::abs(e2));
    }
  }
  return e;
}

TEST(PaperExample, FiniteTimeConvergenceAtDeltaOneEMinusFive) {
  // The bounds: after t = 0.5 s, |e2| < 5e-3 and |e1| < 1e-6 (noise-free, δ = 1e-5).
  const PaperExampleRun run = run_paper_example({});
  const Errors e = errors_after(run, 0.5);
  EXPECT_LT(e.max_e2_after, 5e-3);
  EXPECT_LT(e.max_e1_after, 1e-6);
}

TEST(PaperExample, ReproducesTheShapeOfFigure2) {
  // Fig. 2: e2 starts at 0, dips to between −1.2 and −1.0 (read off its axis grid) and is back
  // at zero well before t = 0.3 s; the observer starts at x̂ = 0.
  PaperExampleConfig config;
  const PaperExampleRun run = run_paper_example(config);
  EXPECT_EQ(run.truth[0].qdot[0] - run.estimate[0].qdot[0], 0.0);
  const Errors e = errors_after(run, 0.0);
  EXPECT_GT(e.min_signed_e2, -1.2);
  EXPECT_LT(e.min_signed_e2, -1.0);
  const PaperExampleSummary s = summarize(config, run);
  ASSERT_TRUE(s.velocity.convergence_time.has_value());
  EXPECT_LT(*s.velocity.convergence_time, 0.3);
}

TEST(PaperExample, ConvergesWhenTheControllerIsFedTheEstimate) {
  // Remark 1: observer and controller are designed apart; feeding back x̂ still converges.
  PaperExampleConfig config;
  config.feedback = ControllerFeedback::kEstimate;
  const Errors e = errors_after(run_paper_example(config), 0.5);
  EXPECT_LT(e.max_e2_after, 5e-3);
  EXPECT_LT(e.max_e1_after, 1e-6);
}

TEST(PaperExample, Theorem2OrdersHold) {
  // max |e1| ∝ δ², max |e2| ∝ δ after convergence: slopes in [1.8, 2.2] and [0.9, 1.1].
  const Theorem2Result r = run_theorem2_sweep({}, {1e-3, 3e-4, 1e-4, 3e-5, 1e-5});
  EXPECT_GE(r.position_fit.slope, 1.8);
  EXPECT_LE(r.position_fit.slope, 2.2);
  EXPECT_GE(r.velocity_fit.slope, 0.9);
  EXPECT_LE(r.velocity_fit.slope, 1.1);
  for (const Theorem2Point& p : r.points) {
    EXPECT_LE(p.max_position_error, r.gamma1 * p.delta * p.delta * (1 + 1e-12));
    EXPECT_LE(p.max_velocity_error, r.gamma2 * p.delta * (1 + 1e-12));
  }
}

TEST(PaperExample, PaperGainsDoNotSatisfyCondition5) {
  // λ = 17 is below sqrt(2/3)·37 = 30.2, the bound of (5) as q → 0; reported, not hidden.
  const PaperExampleConfig config;
  const PaperExampleSummary s = summarize(config, run_paper_example(config));
  EXPECT_FALSE(s.gain_check.satisfied);
  EXPECT_GT(s.lambda_infimum, 30.0);
}

TEST(PaperExample, ComparisonRowsAreTheStudysCells) {
  // The paper's side-by-side table and the study bench/scenarios/paper_example.json are one
  // computation: each row is, bit for bit, the cell of the scenario file's case (its plant,
  // controller, initial state and bands) for the same estimator and params.
  PaperExampleConfig config;
  config.delta = 1e-4;
  config.duration = 0.6;
  config.accuracy_window_start = 0.3;
  config.estimators = {"super_twisting", "luenberger", "ekf_friction", "levant"};
  const CaseSpec paper = paper_case(config);
  const std::vector<EstimatorOutcome> rows = compare_estimators(config);

  const std::filesystem::path file = std::filesystem::path(STOBENCH_SOURCE_DIR) / "bench/scenarios/paper_example.json";
  std::ifstream in(file);
  nlohmann::json scenario = nlohmann::json::parse(in);
  scenario["sampling"] = {{"delta", config.delta}, {"duration", config.duration}};
  scenario["metrics"]["min_dwell"] = 0.0;
  scenario["metrics"]["accuracy_window_start"] = config.accuracy_window_start;
  // The super-twisting observer at the scenario file's gains (the paper's), every other estimator at the
  // params the paper's case resolved from its rules.
  const nlohmann::json paper_gains = scenario["estimators"][0]["params"];
  ASSERT_EQ(scenario["estimators"][0]["name"], "super_twisting");
  scenario["estimators"] = nlohmann::json::array();
  for (const EstimatorSpec& e : paper.estimators) {
    scenario["estimators"].push_back(
        {{"name", e.name}, {"params", e.name == "super_twisting" ? paper_gains : e.params}});
  }
  const CellResult study = run_cell(parse_case(scenario, file.string()), 0, 0, 1);

  ASSERT_EQ(rows.size(), config.estimators.size());
  ASSERT_EQ(study.estimators.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(rows[i].label);
    EXPECT_EQ(rows[i].params, study.estimators[i].params);
    ASSERT_TRUE(rows[i].max_velocity_error_in_window.has_value());
    CellResult one;
    one.estimators = {rows[i], study.estimators[i]};
    for (EstimatorOutcome& o : one.estimators) o.ns_per_step = 0.0;  // measured, not reproducible
    const nlohmann::json j = to_json(one)["estimators"];
    EXPECT_EQ(j[0], j[1]);
  }
}

TEST(PaperExample, RejectsBadParameters) {
  for (double delta : {0.0, -1e-5}) {
    PaperExampleConfig c;
    c.delta = delta;
    EXPECT_THROW(run_paper_example(c), std::invalid_argument) << delta;
  }
  PaperExampleConfig c;
  c.alpha = -20.0;
  EXPECT_THROW(run_paper_example(c), std::invalid_argument);
  c = {};
  c.q = 1.0;
  EXPECT_THROW(run_paper_example(c), std::invalid_argument);
  c = {};
  c.duration = 1e-6;  // shorter than one sample
  EXPECT_THROW(run_paper_example(c), std::invalid_argument);
}

TEST(PaperExample, ComparisonKeepsTheSuperTwistingSummary) {
  // The side-by-side row of super_twisting is the paper example's own observer: same metrics.
  PaperExampleConfig config;
  config.delta = 1e-4;
  config.duration = 0.6;
  config.estimators = {"levant", "super_twisting"};
  const PaperExampleRun run = run_paper_example(config);
  const PaperExampleSummary summary = summarize(config, run);
  const std::vector<EstimatorOutcome> rows = compare_estimators(config);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].label, "levant");
  EXPECT_EQ(rows[1].label, "super_twisting");
  EXPECT_EQ(rows[1].velocity.peak, summary.velocity.peak);
  EXPECT_EQ(rows[1].max_velocity_error_in_window, summary.max_velocity_error_in_window);
  EXPECT_EQ(comparison_row_to_json(rows[1])["velocity_error"], to_json(summary)["velocity_error"]);
}

}  // namespace
}  // namespace stobench
