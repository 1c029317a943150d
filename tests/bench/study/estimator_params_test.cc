// Every table row carries the parameters its estimator resolved to (a rule's gains, δ, the scheme,
// the nominal model), through the cell files and a merge alike.

#include <gtest/gtest.h>

#include "bench/study/case_spec.h"
#include "bench/study/cell_files.h"
#include "bench/study/cell_runner.h"
#include "bench/study/result_table.h"
#include "bench/study/scenario.h"
#include "stobench/estimators/gain_design.h"

namespace stobench {
namespace {

TEST(EstimatorParams, ARowCarriesWhatTheRuleResolvedTo) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "params",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.5], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-4, "duration": 0.05},
    "estimators": [{"name": "super_twisting", "label": "given", "params": {"alpha": 20, "lambda": 17}},
                   {"name": "super_twisting", "label": "rule", "params": {"rule": "condition5", "f_plus": 12, "q": 0.2}}],
    "sweep": {"sampling.delta": [1e-4, 2e-4]}
  })");
  const Scenario s = parse_scenario(j, "inline");
  std::vector<CellResult> cells;
  for (int g = 0; g < 2; ++g) {
    // Through a cell file's JSON, as a resumed or merged study reads its cells.
    const CellResult cell = run_cell(parse_case(s.grid[g].scenario, "inline"), g, 0, s.base_seed);
    cells.push_back(cell_from_json(to_json(cell), "cell"));
  }
  const nlohmann::json rows = build_table(s, cells, nlohmann::json::object()).at("rows");
  ASSERT_EQ(rows.size(), 4u);
  // Condition (5) with f+ = 12, q = 0.2 and the default safety 1.1, computed here on its own.
  const SuperTwistingGains expected = design_gains_condition5(12, 0.2, 1.1);
  for (int g = 0; g < 2; ++g) {
    const nlohmann::json& given = rows[2 * g].at("estimator_params");
    const nlohmann::json& rule = rows[2 * g + 1].at("estimator_params");
    EXPECT_EQ(given.at("alpha"), nlohmann::json::array({20.0}));
    EXPECT_EQ(given.at("lambda"), nlohmann::json::array({17.0}));
    EXPECT_DOUBLE_EQ(rule.at("alpha").at(0).get<double>(), expected.alpha);
    EXPECT_DOUBLE_EQ(rule.at("lambda").at(0).get<double>(), expected.lambda);
    // δ is the grid point's, and the model the one the estimator was built with.
    EXPECT_EQ(rule.at("delta"), g == 0 ? 1e-4 : 2e-4);
    EXPECT_EQ(rule.at("discretization"), "explicit_euler");
    EXPECT_TRUE(rule.at("model").is_object());
  }
  // The table reader accepts them, and refuses what is not an object.
  nlohmann::json table = build_table(s, cells, nlohmann::json::object());
  EXPECT_NO_THROW(parse_table(table.dump(), "inline"));
  table["rows"][0]["estimator_params"] = 3;
  EXPECT_THROW(parse_table(table.dump(), "inline"), std::invalid_argument);
}

}  // namespace
}  // namespace stobench
