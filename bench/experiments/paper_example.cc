#include "bench/experiments/paper_example.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bench/registry/tuned_params.h"
#include "stobench/plants/json_description.h"
#include "stobench/plants/twisting_controller.h"

namespace stobench {
namespace {

const char* to_string(ObserverStart s) { return s == ObserverStart::kZero ? "zero" : "measured_position"; }
const char* to_string(ControllerFeedback f) { return f == ControllerFeedback::kTrueState ? "true_state" : "estimate"; }

using PaperModel = PlantNominalModel<Pendulum>;

/// The observer in the loop, recording its equivalent injection after each step (into a vector
/// reserved for every sample beforehand, so a step does not allocate).
class RecordingObserver : public StepsBySample<RecordingObserver, 1> {
 public:
  static constexpr int kDim = 1;
  RecordingObserver(PaperObserver& observer, std::vector<double>& injection)
      : observer_(observer), injection_(injection) {}
  void reset(const Estimate<1>& x0) { observer_.reset(x0); }
  const Estimate<1>& update(double t, const Vec<1>& y) noexcept { return observer_.update(t, y); }
  void propagate(const Vec<1>& u) noexcept {
    observer_.propagate(u);
    injection_.push_back(observer_.equivalent_injection()[0]);
  }
  const Estimate<1>& estimate() const { return observer_.estimate(); }
  long rejected_measurements() const { return observer_.rejected_measurements(); }
  std::string_view name() const { return observer_.name(); }

 private:
  PaperObserver& observer_;
  std::vector<double>& injection_;
};

/// The terms of the observer's model in the paper's example: input, gravity and viscous terms, no Coulomb.
constexpr NominalTerms kPaperObserverTerms{.gravity = true, .viscous_friction = true, .dry_friction = false};

PaperModel paper_observer_model() { return PaperModel(Pendulum::paper(), kPaperObserverTerms); }

Estimate<1> initial_state() {
  Estimate<1> x0;
  x0.q[0] = std::numbers::pi / 4.0;  // θ(0) = π/4, θ̇(0) = 0
  return x0;
}

Estimate<1> observer_start(const PaperExampleConfig& config) {
  Estimate<1> xhat0;
  if (config.observer_start == ObserverStart::kMeasuredPosition) xhat0.q = initial_state().q;
  return xhat0;
}

}  // namespace

void PaperExampleConfig::validate() const {
  SamplingOptions{delta, duration, truth}.validate();
  require_positive(alpha, "paper_example.alpha");
  require_positive(lambda, "paper_example.lambda");
  require_non_negative(f_plus, "paper_example.f_plus");
  require(std::isfinite(q) && q > 0.0 && q < 1.0,
          "paper_example.q must lie strictly between 0 and 1, got " + describe_value(q));
  require_positive(injection_time_constant, "paper_example.injection_time_constant");
  require_positive(position_band, "paper_example.position_band");
  require_positive(velocity_band, "paper_example.velocity_band");
  for (const std::string& name : estimators) {
    require(std::find(estimator_names().begin(), estimator_names().end(), name) != estimator_names().end(),
            "paper_example.estimators: unknown estimator \"" + name + "\"");
  }
  require(
      std::isfinite(accuracy_window_start) && accuracy_window_start >= 0.0 && accuracy_window_start < duration,
      "paper_example.accuracy_window_start must lie in [0, duration), got " + describe_value(accuracy_window_start));
}

nlohmann::json PaperExampleConfig::describe() const {
  return {{"plant", Pendulum::paper().describe()},
          {"controller", TwistingController<1>{}.describe()},
          {"controller_feedback", to_string(feedback)},
          {"initial_state", {{"q", std::numbers::pi / 4.0}, {"qdot", 0.0}}},
          {"observer",
           {{"name", "super_twisting"},
            {"alpha", alpha},
            {"lambda", lambda},
            {"start", to_string(observer_start)},
            {"discretization", discretization_name(discretization)},
            {"injection_time_constant", injection_time_constant},
            {"model", paper_observer_model().describe()}}},
          {"sampling", SamplingOptions{delta, duration, truth}.describe()},
          {"f_plus", f_plus},
          {"q", q},
          {"position_band", position_band},
          {"velocity_band", velocity_band},
          {"accuracy_window_start", accuracy_window_start},
          {"estimators", estimators},
          {"knowledge", to_json(paper_knowledge(*this))},
          {"seed", nullptr},
          {"seed_note", "no randomness: noise-free measurements"}};
}

PaperObserver make_paper_observer(const PaperExampleConfig& config) {
  return PaperObserver(
      paper_observer_model(), {Vec<1>(config.alpha), Vec<1>(config.lambda)}, config.delta,
      {.discretization = config.discretization, .injection_time_constant = config.injection_time_constant});
}

PaperExampleRun run_paper_example(const PaperExampleConfig& config) {
  config.validate();
  const Pendulum plant = Pendulum::paper();
  const TwistingController<1> controller{};
  const SamplingOptions sampling{config.delta, config.duration, config.truth};
  const Estimate<1> x0 = initial_state();
  const Estimate<1> xhat0 = observer_start(config);

  PaperObserver observer = make_paper_observer(config);

  PaperExampleRun result;
  SampledRun<1> run;
  if (config.feedback == ControllerFeedback::kTrueState) {
    run = simulate_sampled(plant, controller, x0, sampling);
    observer.reset(xhat0);
    result.estimate.reserve(run.samples.size());
    result.equivalent_injection.reserve(run.samples.size());
    for (const Sample<1>& s : run.samples) {
      result.estimate.push_back(observer.step(s));
      result.equivalent_injection.push_back(observer.equivalent_injection()[0]);
    }
  } else {
    result.equivalent_injection.reserve(sampling.sample_count());
    RecordingObserver recording(observer, result.equivalent_injection);
    run = simulate_with_estimate_feedback(plant, controller, x0, sampling, recording, xhat0);
    result.estimate = std::move(run.fed_back);
  }
  result.t.reserve(run.samples.size());
  for (const Sample<1>& s : run.samples) result.t.push_back(s.t);
  result.truth = std::move(run.truth);
  result.samples = std::move(run.samples);
  return result;
}

PaperExampleSummary summarize(const PaperExampleConfig& config, const PaperExampleRun& run) {
  const Pendulum plant = Pendulum::paper();
  PaperExampleSummary s;
  for (const Estimate<1>& x : run.truth) {
    s.max_friction_term =
        std::max(s.max_friction_term, std::abs(plant.joint_friction.force(x.qdot[0])) / plant.inertia);
  }
  // The metrics of the comparison's rows (the cell runner's), on this run's errors.
  std::vector<double> e1(run.t.size()), e2(run.t.size());
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    e1[k] = std::abs(run.truth[k].q[0] - run.estimate[k].q[0]);
    e2[k] = std::abs(run.truth[k].qdot[0] - run.estimate[k].qdot[0]);
  }
  EstimatorOutcome errors;
  set_error_metrics(paper_case(config), run.t, e1, e2, errors);
  s.position = errors.position;
  s.velocity = errors.velocity;
  s.max_position_error_in_window = *errors.max_position_error_in_window;
  s.max_velocity_error_in_window = *errors.max_velocity_error_in_window;
  s.gain_check = check_condition5(config.alpha, config.lambda, config.f_plus, config.q);
  s.lambda_infimum = config.alpha > config.f_plus ? condition5_lambda_infimum(config.alpha, config.f_plus)
                                                  : std::numeric_limits<double>::infinity();
  return s;
}

ScenarioKnowledge paper_knowledge(const PaperExampleConfig& config) {
  const Pendulum p = Pendulum::paper();
  const TwistingController<1> controller{};
  const double gravity_bound = 0.5 * p.mass * p.gravity * p.length / p.inertia;
  const Estimate<1> error0{initial_state().q - observer_start(config).q, initial_state().qdot};
  return {.delta = config.delta,
          .noise_std = 0.0,
          .f_plus = config.f_plus,
          .acceleration_bound = (controller.r1 + controller.r2) / p.inertia + gravity_bound + config.f_plus,
          // A spread must be > 0: when the observer starts at the measured position, the
          // position is known to the (zero) noise; 1e-3 rad stands for "small".
          .initial_position_spread = std::max(std::abs(error0.q[0]), 1e-3),
          .initial_velocity_spread = std::max(std::abs(error0.qdot[0]), controller.amplitude * controller.omega),
          .condition5_q = config.q};
}

CaseSpec paper_case(const PaperExampleConfig& config) {
  config.validate();
  const ScenarioKnowledge knowledge = paper_knowledge(config);
  const Estimate<1> x0 = initial_state();
  CaseSpec c;
  // The registry's defaults of these types are the paper's: Pendulum::paper() and TwistingController's
  // r1 = 2, r2 = 1, θd = sin t.
  c.plant = {{"type", "pendulum"}};
  c.plant_path = "paper_example.plant";
  c.q0 = {x0.q[0]};
  c.qdot0 = {x0.qdot[0]};
  c.initial_state_path = "paper_example.initial_state";
  c.controller = {{"type", "twisting"}};
  c.controller_path = "paper_example.controller";
  c.feedback = config.feedback;
  c.sampling = SamplingOptions{config.delta, config.duration, config.truth};
  c.position_band = config.position_band;
  c.velocity_band = config.velocity_band;
  c.min_dwell = 0.0;
  c.accuracy_window_start = config.accuracy_window_start;
  for (std::size_t i = 0; i < config.estimators.size(); ++i) {
    const std::string& name = config.estimators[i];
    EstimatorSpec e;
    e.name = name;
    e.label = name;
    // The super-twisting observer keeps the paper's gains and scheme; every other estimator its rule's.
    e.params = name == "super_twisting"
                   ? nlohmann::json{{"alpha", config.alpha},
                                    {"lambda", config.lambda},
                                    {"discretization", std::string(discretization_name(config.discretization))},
                                    {"injection_time_constant", config.injection_time_constant}}
                   : tuned_params(name, knowledge);
    e.model_terms = kPaperObserverTerms;
    e.initial_estimate.kind = config.observer_start == ObserverStart::kMeasuredPosition
                                  ? InitialEstimateSpec::Kind::kMeasured
                                  : InitialEstimateSpec::Kind::kZero;
    e.path = "paper_example.estimators[" + std::to_string(i) + "]";
    c.estimators.push_back(std::move(e));
  }
  return c;
}

std::vector<EstimatorOutcome> compare_estimators(const PaperExampleConfig& config) {
  return run_cell(paper_case(config), 0, 0, 1).estimators;
}

nlohmann::json comparison_row_to_json(const EstimatorOutcome& row) {
  return {{"name", row.label},
          {"params", row.params},
          {"position_error", to_json(row.position)},
          {"velocity_error", to_json(row.velocity)},
          {"max_position_error_in_window", *row.max_position_error_in_window},
          {"max_velocity_error_in_window", *row.max_velocity_error_in_window}};
}

nlohmann::json to_json(const PaperExampleSummary& s) {
  nlohmann::json check = to_json(s.gain_check);
  if (std::isfinite(s.lambda_infimum)) check["lambda_infimum_over_q"] = s.lambda_infimum;
  return {{"position_error", to_json(s.position)},
          {"velocity_error", to_json(s.velocity)},
          {"max_position_error_in_window", s.max_position_error_in_window},
          {"max_velocity_error_in_window", s.max_velocity_error_in_window},
          {"max_friction_term", s.max_friction_term},
          {"condition5", check}};
}

}  // namespace stobench
