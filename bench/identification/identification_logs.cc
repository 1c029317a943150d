#include "bench/identification/identification_logs.h"

#include <sstream>

#include "bench/io/json_reader.h"
#include "bench/io/provenance.h"
#include "bench/registry/plant_registry.h"
#include "bench/study/case_spec.h"
#include "bench/study/scenario.h"
#include "stobench/estimators/parameter_checks.h"
#include "stobench/plants/random.h"

namespace stobench {
namespace {

/// The identification examples' input: 1 N m RMS over 0.25 ... 1.5 Hz, which keeps both built-in
/// plants sliding most of the time (few stick phases, which the fit leaves out).
nlohmann::json example_input() {
  const MultisineInput<1> m = schroeder_multisine<1>(1.0, 0.25, 6);
  return {{"type", "multisine"}, {"amplitudes", m.amplitudes}, {"frequencies", m.frequencies}};
}

nlohmann::json example_scenario(const std::string& name, const std::string& description, const nlohmann::json& plant,
                                double f_plus) {
  return {{"schema", kScenarioSchema},
          {"name", name},
          {"description", description},
          {"plant", plant},
          {"initial_state", {{"q", {0.0}}, {"qdot", {0.0}}}},
          {"controller", example_input()},
          {"sampling", {{"delta", 1e-3}, {"duration", 10.0}, {"truth_max_substep", 1e-5}}},
          {"seeds", {{"base", 1}, {"count", 1}}},
          // Runnable as a study too: the observer with the condition-(5) gains for its unknown
          // dry friction, f+ = max |dry| / J.
          {"estimators", {{{"name", "super_twisting"}, {"params", {{"rule", "condition5"}, {"f_plus", f_plus}}}}}}};
}

}  // namespace

std::vector<std::string> built_in_log_scenario_names() { return {"pendulum", "stribeck_joint"}; }

std::optional<nlohmann::json> built_in_log_scenario(const std::string& name) {
  if (name == "pendulum") {
    // Fc / J = 0.25 / 0.05.
    return example_scenario("pendulum_log",
                            "The paper's pendulum (Section 4) driven open loop by a Schroeder multisine",
                            {{"type", "pendulum"}}, 5.0);
  }
  if (name == "stribeck_joint") {
    // J q'' + P(q') = u with Stribeck friction (Fc 0.25, Fs 0.4, vs 0.2 rad/s, sigma2 0.2); Fs / J = 0.8.
    return example_scenario("stribeck_joint_log",
                            "A block of inertia 0.5 with Stribeck friction driven open loop by a Schroeder multisine",
                            {{"type", "mass_spring"},
                             {"mass", 0.5},
                             {"stiffness", 0.0},
                             {"friction",
                              {{"law", "stribeck"},
                               {"coulomb", 0.25},
                               {"static_friction", 0.4},
                               {"stribeck_velocity", 0.2},
                               {"viscous", 0.2},
                               {"shape", 2.0}}}},
                            0.8);
  }
  return std::nullopt;
}

SimulatedLog simulate_log(const nlohmann::json& document, const std::string& source,
                          const SimulatedLogOptions& options) {
  const Scenario scenario = parse_scenario(document, source);
  if (scenario.grid.size() > 1) {
    throw JsonInputError(source + ": $.sweep", "a log is one run; this scenario sweeps " +
                                                   std::to_string(scenario.grid.size()) +
                                                   " grid points (remove the sweep)");
  }
  const CaseSpec c = parse_case(scenario.grid.front().scenario, source + ": $");
  if (c.feedback == ControllerFeedback::kEstimate) {
    throw JsonInputError(
        c.controller_path + ".feedback",
        "simulate-log feeds the controller the true state; give \"true_state\" (or an open-loop input)");
  }
  const std::uint64_t seed = options.seed.value_or(replicate_seed(scenario.base_seed, 0));
  SamplingOptions sampling = c.sampling;
  sampling.sensor.seed = seed;
  // The outliers' own stream, so that adding them leaves the sensor's draws unchanged.
  std::uint64_t outlier_state = seed;
  const LogNoise outliers{.position_std = 0.0,
                          .quantization = 0.0,
                          .outlier_fraction = options.outlier_fraction,
                          .outlier_size = options.outlier_size,
                          .seed = splitmix64(outlier_state)};
  SimulatedLog out;
  out.run = visit_plant(c.plant, c.plant_path, [&](const auto& plant) {
    using Plant = std::decay_t<decltype(plant)>;
    return generate_log(plant, make_controller(c.controller, c.controller_path, plant), sampling, outliers,
                        initial_state<Plant::kDim>(c));
  });
  if (options.with_velocity) out.run.log.qdot = out.run.true_velocity;
  out.header = {{"kind", "simulated_log"},
                {"provenance", provenance_json()},
                {"scenario", scenario.grid.front().scenario},
                {"seed", seed},
                {"outliers", outliers.describe()},
                {"with_velocity", options.with_velocity}};
  return out;
}

std::string simulated_log_csv(const SimulatedLog& log) {
  std::string text;
  std::istringstream lines(log.header.dump(2));
  for (std::string line; std::getline(lines, line);) text += "# " + line + "\n";
  return text + log_to_csv(log.run.log);
}

}  // namespace stobench
