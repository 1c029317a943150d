#include "bench/tuning/gain_tuner.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "bench/io/json_reader.h"
#include "bench/registry/estimator_set.h"
#include "bench/study/case_spec.h"
#include "bench/tuning/nelder_mead.h"
#include "stobench/estimators/gain_design.h"
#include "stobench/estimators/tuning_rules.h"
#include "tests/support/run_command.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

// --- The optimizer core, on functions whose minimum is known analytically. ---

double rosenbrock(const std::vector<double>& x) {
  return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
}

TEST(NelderMead, FindsTheRosenbrockMinimum) {
  NelderMeadOptions o;
  o.max_evaluations = 2000;
  o.x_tolerance = 1e-9;
  o.f_tolerance = 1e-14;
  const NelderMeadResult r = minimize_nelder_mead(rosenbrock, {-1.2, 1.0}, o);
  // The minimum is (1, 1), f = 0. With a simplex converged to 1e-9, the vertices sit within
  // ~1e-5 of it along the valley (f ~ (Δx)² there); 1e-4 leaves margin.
  EXPECT_NEAR(r.x[0], 1.0, 1e-4);
  EXPECT_NEAR(r.x[1], 1.0, 1e-4);
  EXPECT_LT(r.value, 1e-8);
  EXPECT_LE(r.evaluations, o.max_evaluations + 3);  // the budget is checked between iterations (≤ n + 1 more)
}

TEST(NelderMead, FindsAShiftedQuadraticMinimumAndAvoidsInfeasiblePoints) {
  // f = Σ i (x_i − i)², infeasible (NaN) where x_0 < 0.5: the minimum (1, 2, 3) is feasible.
  const auto f = [](const std::vector<double>& x) {
    if (x[0] < 0.5) return std::nan("");
    double s = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      s += static_cast<double>(i + 1) * std::pow(x[i] - static_cast<double>(i + 1), 2);
    return s;
  };
  NelderMeadOptions o;
  o.max_evaluations = 3000;
  o.x_tolerance = 1e-8;
  o.f_tolerance = 1e-14;
  const NelderMeadResult r = minimize_nelder_mead(f, {0.6, 0.0, 0.0}, o);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.x[i], i + 1.0, 1e-6) << i;  // x tolerance 1e-8, margin 100
  EXPECT_TRUE(std::isfinite(r.value));
}

TEST(NelderMead, IsAPureFunctionOfTheSeedAndRestartsDifferPerSeed) {
  // A two-well function: restarts matter, and their simplices depend on the seed.
  const auto f = [](const std::vector<double>& x) {
    return std::min(std::pow(x[0] - 2, 2) + std::pow(x[1], 2), 0.5 + std::pow(x[0] + 2, 2) + std::pow(x[1], 2));
  };
  NelderMeadOptions o;
  o.restarts = 3;
  o.max_evaluations = 400;
  o.seed = 7;
  const NelderMeadResult a = minimize_nelder_mead(f, {-1.5, 0.3}, o), b = minimize_nelder_mead(f, {-1.5, 0.3}, o);
  EXPECT_EQ(a.x, b.x);  // bit for bit
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_GE(a.searches, 2);
}

TEST(NelderMead, LeavesAPlateauForTheBetterSide) {
  // f = 1 on (−2.5, 2.5), a penalty plateau around x0 = 0; outside, two wells, the deeper at 4. The
  // first simplex {0, 0.5} is flat; the probes at ±0.5, ±1, ±2, ±4 find both wells and take the
  // deeper one.
  const auto f = [](const std::vector<double>& x) {
    if (std::abs(x[0]) < 2.5) return 1.0;
    return x[0] > 0 ? std::pow(x[0] - 4, 2) : 0.5 + std::pow(x[0] + 4, 2);
  };
  NelderMeadOptions o;
  o.max_evaluations = 100;
  o.x_tolerance = 1e-6;
  const NelderMeadResult r = minimize_nelder_mead(f, {0.0}, o);
  EXPECT_NEAR(r.x[0], 4.0, 1e-3);  // f ~ (Δx)² at the bottom; x tolerance 1e-6, f tolerance 1e-4
  EXPECT_LT(r.value, 1e-6);
}

TEST(NelderMead, RejectsBadOptionsNamingThem) {
  NelderMeadOptions o;
  o.initial_step = -1;
  try {
    minimize_nelder_mead(rosenbrock, {0, 0}, o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("initial_step"), std::string::npos) << e.what();
  }
  o = {};
  o.max_evaluations = 2;
  EXPECT_THROW(minimize_nelder_mead(rosenbrock, {0, 0}, o), std::invalid_argument);
}

// --- The tuner, on short runs of the paper's pendulum sampled at 1 kHz. ---

/// The paper's example, by default 1.5 s at δ = 1e-3 (1500 samples a cell), with one estimator "sto".
nlohmann::json pendulum_scenario(const nlohmann::json& params, double delta = 1e-3, double duration = 1.5) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "schema": "stobench/scenario/v1",
    "name": "tune_test",
    "plant": {"type": "pendulum"},
    "initial_state": {"q": [0.7853981633974483], "qdot": [0.0]},
    "controller": {"type": "twisting"},
    "sampling": {"delta": 1e-3, "duration": 1.5},
    "seeds": {"base": 3, "count": 1},
    "metrics": {"position_band": 1e-4, "velocity_band": 0.1}
  })");
  j["sampling"] = {{"delta", delta}, {"duration", duration}};
  j["estimators"] = {{{"name", "super_twisting"},
                      {"label", "sto"},
                      {"params", params},
                      {"model", {{"gravity", true}, {"viscous_friction", true}, {"dry_friction", false}}}}};
  return j;
}

TuneOptions small_tune(std::vector<std::string> params) {
  TuneOptions o;
  o.estimator = "sto";
  o.params = std::move(params);
  o.train_seeds = 1;
  o.test_seeds = 1;
  o.seed = 11;
  o.search.max_evaluations = 80;
  o.search.restarts = 2;
  o.search.x_tolerance = 1e-2;
  o.threads = 2;
  return o;
}

TEST(GainTuner, FindsTheBestLambdaOfAnExhaustiveSearch) {
  // α fixed at the paper's 20; λ tuned alone, from the paper's 17. The reference is a fine
  // log-spaced grid of λ on [2, 40] (ratio 1.038 between neighbours).
  const Scenario s = parse_scenario(pendulum_scenario({{"alpha", 20}, {"lambda", 17}}), "inline");
  const TuneOptions o = small_tune({"lambda"});
  const std::vector<std::uint64_t> train = {replicate_seed(o.seed, 0)};
  constexpr int kGrid = 81;
  const double step = std::log(20.0) / (kGrid - 1);
  std::vector<double> lambdas, js;
  for (int i = 0; i < kGrid; ++i) {
    lambdas.push_back(2.0 * std::exp(i * step));
    js.push_back(
        evaluate_params(s, "sto", {{"alpha", 20}, {"lambda", lambdas.back()}}, train, o.objective, 2).objective);
  }
  const double best_j = *std::min_element(js.begin(), js.end());
  ASSERT_LT(best_j, o.objective.not_converged_penalty);
  // The objective is only piecewise smooth in λ (convergence times are quantized to δ, the
  // chattering error depends on the phase of the sampling), so it has shallow local minima a few
  // per cent apart. Found means: within 2 % of the grid's best J, at a λ inside the span of the
  // grid points that are that good (widened by one grid step).
  constexpr double kTolerance = 0.02;
  double low = INFINITY, high = 0;
  for (int i = 0; i < kGrid; ++i) {
    if (js[i] <= best_j * (1 + kTolerance)) low = std::min(low, lambdas[i]), high = std::max(high, lambdas[i]);
  }
  const TuneResult r = tune_gains(s, o);
  EXPECT_LE(r.train_tuned.objective, best_j * (1 + kTolerance));
  EXPECT_GE(std::log(r.tuned_values[0]), std::log(low) - step) << "near-optimal λ in [" << low << ", " << high << "]";
  EXPECT_LE(std::log(r.tuned_values[0]), std::log(high) + step) << "near-optimal λ in [" << low << ", " << high << "]";
  EXPECT_EQ(r.tuned_params["alpha"], 20);  // an untuned param is kept as given
}

TEST(GainTuner, TunedGainsAreNoWorseThanTheRuleGainsOnHeldOutSeeds) {
  // Start from the gains condition (5) gives for the bound of the unmodelled Coulomb friction,
  // f+ = 0.25 N·m / 0.05 kg·m² = 5 rad/s². At δ = 1e-4 these gains converge into the band (at
  // 1e-3 they do not, and the comparison with a penalty would be empty).
  constexpr double kFPlus = 5.0;
  const SuperTwistingGains rule = design_gains_condition5(kFPlus, 0.5);
  const Scenario s =
      parse_scenario(pendulum_scenario({{"alpha", rule.alpha}, {"lambda", rule.lambda}}, 1e-4, 0.8), "inline");
  TuneOptions o = small_tune({"alpha", "lambda"});
  o.search.max_evaluations = 60;
  const TuneResult r = tune_gains(s, o);
  std::vector<std::uint64_t> test;
  for (int k = 0; k < o.test_seeds; ++k) test.push_back(replicate_seed(o.seed, o.train_seeds + k));
  const Evaluation by_rule =
      evaluate_params(s, "sto", {{"rule", "condition5"}, {"f_plus", kFPlus}, {"q", 0.5}}, test, o.objective, 2);
  ASSERT_EQ(by_rule.converged, by_rule.cells);
  EXPECT_LE(r.test_tuned.objective, by_rule.objective);
  EXPECT_LE(r.train_tuned.objective, r.train_start.objective);  // the search keeps its best point
  EXPECT_EQ(r.test_tuned.converged, r.test_tuned.cells);
}

// --- Every estimator from its tuning rule, on noisy samples. ---

TEST(NaturalTuningParams, EveryEstimatorHasThemAndItsRuleGivesEachAsAPositiveNumber) {
  ScenarioKnowledge k;
  k.delta = 1e-3;
  k.f_plus = 17;
  k.acceleration_bound = 82.886;
  for (std::string_view name : estimator_names()) {
    const std::vector<std::string> keys = natural_tuning_params(name);
    EXPECT_FALSE(keys.empty()) << name;
    const nlohmann::json rule = tuned_params(name, k);
    for (const std::string& key : keys) {
      // Tunable from the rule on a log scale: the rule gives it, as a number > 0.
      ASSERT_TRUE(rule.contains(key)) << name << "." << key;
      EXPECT_TRUE(rule[key].is_number() && rule[key].get<double>() > 0) << name << "." << key;
    }
  }
  EXPECT_THROW(natural_tuning_params("ukf"), std::invalid_argument);
}

constexpr double kNoiseStd = 1e-4;  // [rad]: the backward difference's noise, √2 σ/δ = 0.14 rad/s, exceeds the band

/// The paper's pendulum at 1 kHz for 1 s, position noise σ = kNoiseStd, every named estimator at
/// its default rule (the knowledge of bench/scenarios/paper_example.json; σ from the sensor). The
/// truth's RK4 step is 1e-4 s, which keeps its error far below the estimators' (the event-driven
/// stick-slip handles the friction's switches).
nlohmann::json noisy_rule_scenario(const std::vector<std::string>& names) {
  nlohmann::json j = pendulum_scenario({{"alpha", 20}, {"lambda", 17}}, 1e-3, 1.0);
  j["sampling"]["truth_max_substep"] = 1e-4;
  j["measurement"] = {{"noise", {{"kind", "gaussian"}, {"std", kNoiseStd}}}};
  j["estimators"] = nlohmann::json::array();
  for (const std::string& name : names) {
    j["estimators"].push_back({{"name", name},
                               {"params",
                                {{"rule", "default"},
                                 {"f_plus", 17},
                                 {"acceleration_bound", 82.886},
                                 {"initial_position_spread", 0.7853981633974483}}}});
  }
  return j;
}

TEST(GainTuner, StartsFromTheRuleAndWritesItsNumbers) {
  const Scenario s = parse_scenario(noisy_rule_scenario({"luenberger"}), "inline");
  TuneOptions o = small_tune({});
  o.estimator = "luenberger";
  o.search.max_evaluations = 8;
  const TuneResult r = tune_gains(s, o);
  EXPECT_EQ(r.keys, natural_tuning_params("luenberger"));
  // The start is what the rule gives for this scenario's knowledge, σ read from its sensor.
  ScenarioKnowledge k;
  k.delta = 1e-3;
  k.noise_std = kNoiseStd;
  k.f_plus = 17;
  k.acceleration_bound = 82.886;
  k.initial_position_spread = 0.7853981633974483;
  const nlohmann::json rule = tuned_params("luenberger", k);
  EXPECT_EQ(r.start_values, (std::vector<double>{rule["omega_n"].get<double>(), rule["zeta"].get<double>()}));
  EXPECT_EQ(r.start_params["rule"], "default");
  EXPECT_FALSE(r.tuned_params.contains("rule"));  // numbers, which make_estimator reads
  EXPECT_EQ(r.tuned_params["omega_n"], r.tuned_values[0]);
  const nlohmann::json file = tuned_gains_json(s, o, r);
  EXPECT_EQ(file["start_params"], r.start_params);
  EXPECT_EQ(apply_tuned_gains(noisy_rule_scenario({"luenberger"}), file, "g.json")["estimators"][0]["params"],
            r.tuned_params);
}

TEST(GainTuner, TunedGainsAreNoWorseThanTheRuleOnHeldOutSeedsForALinearObserverAndAKalmanFilter) {
  // A model-based observer and a model-free filter, each tuned from its rule over 2 noise
  // realizations and evaluated on 3 others. Nothing forces the held-out value down: the search
  // sees the training seeds only, so this checks that what it learns is the filter's bandwidth,
  // not the noise of its training seeds.
  for (const std::string name : {"luenberger", "kalman"}) {
    const Scenario s = parse_scenario(noisy_rule_scenario({name}), "inline");
    TuneOptions o = small_tune({});
    o.estimator = name;
    o.train_seeds = 2;
    o.test_seeds = 3;
    o.search.max_evaluations = 40;
    const TuneResult r = tune_gains(s, o);
    std::vector<std::uint64_t> test;
    for (int k = 0; k < o.test_seeds; ++k) test.push_back(replicate_seed(o.seed, o.train_seeds + k));
    const Evaluation by_rule = evaluate_params(s, name, s.source["estimators"][0]["params"], test, o.objective, 2);
    EXPECT_EQ(by_rule.objective, r.test_start.objective) << name;  // the start is the rule
    ASSERT_EQ(r.test_tuned.converged, r.test_tuned.cells) << name;
    EXPECT_LE(r.test_tuned.objective, by_rule.objective) << name;
    EXPECT_NE(r.tuned_values, r.start_values) << name;  // the rule is not already the optimum
  }
}

TEST(GainTuner, PassesTheSuperTwistingDiscretizationThroughItsRule) {
  nlohmann::json j = noisy_rule_scenario({"super_twisting"});
  j["estimators"][0]["params"]["discretization"] = "semi_implicit";
  const CaseSpec c = parse_case(j, "inline: $");
  EXPECT_EQ(c.estimators[0].params["discretization"], "semi_implicit");
  EXPECT_EQ(c.estimators[0].params["alpha"], design_gains_condition5(17, 0.1).alpha);  // the rule's α = 3 f+
  j = noisy_rule_scenario({"luenberger"});
  j["estimators"][0]["params"]["discretization"] = "semi_implicit";  // not a choice of this estimator
  EXPECT_THROW(parse_case(j, "inline: $"), JsonInputError);
}

TEST(GainTuner, IsDeterministicForASeedWhateverTheThreads) {
  const Scenario s = parse_scenario(pendulum_scenario({{"alpha", 20}, {"lambda", 17}}), "inline");
  TuneOptions o = small_tune({"alpha", "lambda"});
  o.search.max_evaluations = 30;
  o.threads = 1;
  const TuneResult a = tune_gains(s, o);
  o.threads = 2;
  const TuneResult b = tune_gains(s, o);
  EXPECT_EQ(a.tuned_values, b.tuned_values);  // bit for bit
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.train_tuned.objective, b.train_tuned.objective);
}

TEST(GainTuner, RejectsBadOptionsNamingThem) {
  const Scenario s = parse_scenario(pendulum_scenario({{"alpha", 20}, {"lambda", 17}}), "inline");
  const auto message = [&](TuneOptions o) {
    try {
      tune_gains(s, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  TuneOptions o = small_tune({"lambda"});
  o.estimator = "st0";
  EXPECT_NE(message(o).find("did you mean \"sto\""), std::string::npos) << message(o);
  o = small_tune({"beta"});
  EXPECT_NE(message(o).find("$.estimators[0].params.beta"), std::string::npos) << message(o);
  o = small_tune({"lambda"});
  o.objective.metric = "velocity_rsm";
  EXPECT_NE(message(o).find("did you mean \"velocity_rms\""), std::string::npos) << message(o);
  o = small_tune({"lambda"});
  o.train_seeds = 0;
  EXPECT_NE(message(o).find("--train-seeds"), std::string::npos) << message(o);
  nlohmann::json swept = pendulum_scenario({{"alpha", 20}, {"lambda", 17}});
  swept["sweep"] = {{"estimators[0].params.lambda", {10, 17}}};
  o = small_tune({"lambda"});
  try {
    tune_gains(parse_scenario(swept, "inline"), o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sweeps estimators[0].params.lambda"), std::string::npos) << e.what();
  }
}

TEST(TunedGainsFile, ReplacesTheParamsOfTheLabelledEstimator) {
  const nlohmann::json scenario = pendulum_scenario({{"rule", "condition5"}, {"f_plus", 5}});
  const nlohmann::json gains = {
      {"schema", kTunedGainsSchema}, {"estimator", "sto"}, {"params", {{"alpha", 9}, {"lambda", 4}}}};
  const nlohmann::json applied = apply_tuned_gains(scenario, gains, "g.json");
  EXPECT_EQ(applied["estimators"][0]["params"], gains["params"]);
  nlohmann::json other = gains;
  other["estimator"] = "stx";
  try {
    apply_tuned_gains(scenario, other, "g.json");
    FAIL() << "no exception";
  } catch (const JsonInputError& e) {
    EXPECT_EQ(e.path(), "g.json: $.estimator");
    EXPECT_NE(std::string(e.what()).find("did you mean \"sto\""), std::string::npos) << e.what();
  }
  other = gains;
  other["paramz"] = other["params"];
  EXPECT_THROW(apply_tuned_gains(scenario, other, "g.json"), JsonInputError);  // a misspelt key is not ignored
  other = gains;
  other["schema"] = "stobench/tuned-gains/v0";
  EXPECT_THROW(apply_tuned_gains(scenario, other, "g.json"), JsonInputError);
}

TEST(TuneCommandLine, WritesAGainsFileThatRunAccepts) {
  const fs::path dir = fs::temp_directory_path() / ("stobench_test_tune_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scenario = (dir / "s.json").string(), gains = (dir / "g.json").string();
  std::ofstream(scenario) << pendulum_scenario({{"alpha", 20}, {"lambda", 17}}).dump();
  const std::string bin = std::string(STOBENCH_BINARY);
  const testing::CommandResult tune =
      testing::run_command(bin + " tune " + testing::shell_quote(scenario) + " --estimator sto --params alpha,lambda " +
                           "--train-seeds 1 --test-seeds 1 --max-evaluations 12 --out " + testing::shell_quote(gains));
  ASSERT_EQ(tune.exit_code, 0) << tune.output;
  const nlohmann::json file = nlohmann::json::parse(std::ifstream(gains));
  const testing::CommandResult run =
      testing::run_command(bin + " run " + testing::shell_quote(scenario) + " --gains " + testing::shell_quote(gains) +
                           " --quiet --out " + testing::shell_quote(dir.string()));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // The study records the gains it ran with.
  const nlohmann::json recorded = nlohmann::json::parse(std::ifstream(dir / "tune_test" / "scenario.json"));
  EXPECT_EQ(recorded["estimators"][0]["params"], file["params"]);
  const testing::CommandResult bad = testing::run_command(bin + " tune " + testing::shell_quote(scenario) +
                                                          " --estimator sto --params alpha --metric nope");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  fs::remove_all(dir);
}

TEST(TuneCommandLine, TunesSeveralEstimatorsFromTheirRulesIntoOneFileEach) {
  const fs::path dir = fs::temp_directory_path() / ("stobench_test_tune_many_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scenario = (dir / "s.json").string(), gains = (dir / "gains").string();
  nlohmann::json j = noisy_rule_scenario({"luenberger", "levant"});
  j["sampling"]["duration"] = 0.5;
  std::ofstream(scenario) << j.dump();
  const std::string bin = std::string(STOBENCH_BINARY);
  const std::string tune = bin + " tune " + testing::shell_quote(scenario) +
                           " --train-seeds 1 --test-seeds 1 --max-evaluations 6 --threads 2 ";
  // Every label is checked before the first search: a typo costs no search and writes no file.
  const testing::CommandResult typo =
      testing::run_command(tune + "--estimator luenberger,levnat --out-dir " + testing::shell_quote(gains));
  EXPECT_EQ(typo.exit_code, 2) << typo.output;
  EXPECT_NE(typo.output.find("did you mean \"levant\""), std::string::npos) << typo.output;
  EXPECT_FALSE(fs::exists(gains));
  const testing::CommandResult one_file = testing::run_command(tune + "--estimator luenberger,levant --out x.json");
  EXPECT_EQ(one_file.exit_code, 2) << one_file.output;
  EXPECT_NE(one_file.output.find("--out-dir"), std::string::npos) << one_file.output;

  const testing::CommandResult ok =
      testing::run_command(tune + "--estimator luenberger,levant --out-dir " + testing::shell_quote(gains));
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  std::string run =
      bin + " run " + testing::shell_quote(scenario) + " --quiet --out " + testing::shell_quote(dir.string());
  for (const std::string label : {"luenberger", "levant"}) {
    const nlohmann::json file = nlohmann::json::parse(std::ifstream(fs::path(gains) / (label + ".gains.json")));
    EXPECT_EQ(file["estimator"], label);
    std::vector<std::string> tuned;
    for (const auto& [key, value] : file["tuned"].items()) tuned.push_back(key);
    std::vector<std::string> natural = natural_tuning_params(label);
    std::sort(natural.begin(), natural.end());
    EXPECT_EQ(tuned, natural) << label;  // no --params: the natural ones
    run += " --gains " + testing::shell_quote((fs::path(gains) / (label + ".gains.json")).string());
  }
  const testing::CommandResult ran = testing::run_command(run);
  ASSERT_EQ(ran.exit_code, 0) << ran.output;
  const nlohmann::json recorded = nlohmann::json::parse(std::ifstream(dir / "tune_test" / "scenario.json"));
  EXPECT_FALSE(recorded["estimators"][0]["params"].contains("rule"));
  EXPECT_FALSE(recorded["estimators"][1]["params"].contains("rule"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace stobench
