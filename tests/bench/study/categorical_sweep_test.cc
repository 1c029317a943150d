// A sweep axis of strings (a friction law, a discretization, an estimator): each grid point puts
// its category in place, the rows name it, and each row equals the single run with that value.

#include <gtest/gtest.h>

#include "bench/study/case_spec.h"
#include "bench/study/cell_runner.h"
#include "bench/study/result_table.h"
#include "bench/study/scenario.h"
#include "bench/study/table_report.h"
#include "tests/bench/study/scenario_error.h"

namespace stobench {
namespace {

nlohmann::json mass_spring() {
  return nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1", "name": "categorical",
    "plant": {"type": "mass_spring", "stiffness": 10,
              "friction": {"law": "coulomb_viscous", "coulomb": 1, "viscous": 0.4}},
    "initial_state": {"q": [0.1], "qdot": [0.0]},
    "controller": {"type": "step", "amplitude": 3},
    "sampling": {"delta": 1e-3, "duration": 0.1},
    "estimators": [{"name": "super_twisting", "label": "sto",
                    "params": {"alpha": 20, "lambda": 17, "discretization": "explicit_euler"}}]
  })");
}

/// The table of a study run here, cell by cell (one seed).
nlohmann::json table_of(const nlohmann::json& scenario) {
  const Scenario s = parse_scenario(scenario, "inline");
  std::vector<CellResult> cells;
  for (int g = 0; g < static_cast<int>(s.grid.size()); ++g) {
    cells.push_back(run_cell(parse_case(s.grid[g].scenario, "inline"), g, 0, replicate_seed(s.base_seed, 0)));
  }
  return parse_table(build_table(s, cells, nlohmann::json::object()).dump(), "inline");
}

/// A row without what depends on its place in the grid.
nlohmann::json outcome_of(nlohmann::json row) {
  row.erase("grid_index");
  row.erase("parameters");
  return row;
}

TEST(CategoricalSweep, EachRowNamesItsCategoryAndEqualsTheSingleRunWithIt) {
  nlohmann::json swept = mass_spring();
  swept["sweep"] = {{"plant.friction.law", {"coulomb_viscous", "stribeck"}},
                    {"estimators[0].params.discretization", {"explicit_euler", "semi_implicit"}}};
  const nlohmann::json table = table_of(swept);
  const nlohmann::json& rows = table.at("rows");
  ASSERT_EQ(rows.size(), 4u);
  // The axes in the order of their paths, the last fastest.
  int i = 0;
  for (const char* scheme : {"explicit_euler", "semi_implicit"}) {
    for (const char* law : {"coulomb_viscous", "stribeck"}) {
      const nlohmann::json& row = rows.at(i++);
      EXPECT_EQ(row.at("parameters"),
                nlohmann::json({{"plant.friction.law", law}, {"estimators[0].params.discretization", scheme}}));
      nlohmann::json single = mass_spring();
      single["plant"]["friction"]["law"] = law;
      single["estimators"][0]["params"]["discretization"] = scheme;
      EXPECT_EQ(outcome_of(row), outcome_of(table_of(single).at("rows").at(0))) << law << ", " << scheme;
    }
  }
  // Each axis changes the runs (a value not put in place would give equal rows).
  EXPECT_NE(rows.at(0).at("velocity"), rows.at(1).at("velocity"));  // the law
  EXPECT_NE(rows.at(0).at("velocity"), rows.at(2).at("velocity"));  // the discretization
  // The rendered tables name the category.
  EXPECT_NE(render_table(table, "markdown").find("plant.friction.law = stribeck"), std::string::npos);
  EXPECT_NE(render_table(table, "csv").find(",semi_implicit,stribeck,sto,"), std::string::npos)
      << render_table(table, "csv");
}

TEST(CategoricalSweep, ABadCategoryIsRefusedAtItsGridPointAndAStringAxisNeedsAStringField) {
  nlohmann::json unknown = mass_spring();
  unknown["sweep"] = {{"plant.friction.law", {"coulomb_viscous", "stribek"}}};
  const std::string unknown_error = testing::scenario_error(unknown);
  EXPECT_EQ(unknown_error.rfind("inline (grid point 1): $.plant.friction.law: unknown value \"stribek\"", 0), 0u)
      << unknown_error;
  EXPECT_NE(unknown_error.find("(did you mean \"stribeck\"?)"), std::string::npos) << unknown_error;
  nlohmann::json mixed = mass_spring();
  mixed["sweep"] = {{"plant.friction.law", {"stribeck", 2}}};
  EXPECT_EQ(testing::scenario_error(mixed),
            "inline: $.sweep[\"plant.friction.law\"][1]: expected a string, as the axis's first value is, got 2");
  nlohmann::json on_number = mass_spring();
  on_number["sweep"] = {{"plant.stiffness", {"stiff", "soft"}}};
  EXPECT_EQ(testing::scenario_error(on_number),
            "inline: $.sweep[\"plant.stiffness\"]: no string field \"plant.stiffness\" in the scenario (give it a "
            "value there to sweep it)");
  // A swept estimator name needs a label, or the rows of every grid point would bear the first name.
  nlohmann::json names = mass_spring();
  names["estimators"][0] = {{"name", "kalman"}, {"params", {{"rule", "default"}, {"acceleration_bound", 50}}}};
  names["sweep"] = {{"estimators[0].name", {"kalman", "kalman_ca"}}};
  EXPECT_EQ(testing::scenario_error(names),
            "inline (grid point 1): $.estimators: the estimators' labels change across the grid; give a swept "
            "estimator a \"label\" of its own");
  names["estimators"][0]["label"] = "kf";
  EXPECT_EQ(testing::scenario_error(names), "accepted");
}

}  // namespace
}  // namespace stobench
