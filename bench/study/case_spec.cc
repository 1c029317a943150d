#include "bench/study/case_spec.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string_view>

#include "bench/io/json_reader.h"
#include "bench/registry/estimator_set.h"
#include "bench/registry/input_catalogue.h"
#include "bench/registry/plant_registry.h"
#include "bench/registry/rule_knowledge.h"
#include "bench/registry/tuned_params.h"
#include "bench/study/cell_runner.h"
#include "stobench/estimators/gain_design.h"

namespace stobench {
namespace {

/// "model": the NominalTerms keys, and "mismatch": {"parameter_fraction", "parameters", "friction", "inertia"}.
NominalTerms read_model_terms(const nlohmann::json* j, const std::string& path, EstimatorSpec& spec) {
  NominalTerms terms;
  if (!j) return terms;
  JsonObjectReader r(*j, path);
  if (const nlohmann::json* m = r.optional("mismatch")) {
    JsonObjectReader mr(*m, r.child_path("mismatch"));
    spec.mismatch.parameter_fraction = mr.number("parameter_fraction", 0.0);
    ModelOverrides& o = spec.model_overrides;
    if (const nlohmann::json* p = mr.optional("parameters")) o.parameters = *p;
    o.parameters_path = mr.child_path("parameters");
    if (const nlohmann::json* f = mr.optional("friction")) o.friction = *f;
    o.friction_path = mr.child_path("friction");
    if (mr.has("inertia")) o.inertia = mr.positive_number("inertia");
    o.inertia_path = mr.child_path("inertia");
    mr.finish();
    validated_at(spec.mismatch, r.child_path("mismatch"));
  }
  terms.gravity = r.boolean("gravity", terms.gravity);
  terms.viscous_friction = r.boolean("viscous_friction", terms.viscous_friction);
  terms.dry_friction = r.boolean("dry_friction", terms.dry_friction);
  if (const nlohmann::json* s = r.optional("dry_friction_sign")) {
    JsonObjectReader sr(*s, r.child_path("dry_friction_sign"));
    const std::string kind = sr.choice("kind", {"exact", "tanh", "rational"}, "exact");
    const double width = kind == "exact" ? 0.0 : sr.positive_number("width");
    sr.finish();
    terms.dry_friction_sign = kind == "tanh"       ? SignFunction::tanh(width)
                              : kind == "rational" ? SignFunction::rational(width)
                                                   : SignFunction::exact();
  }
  r.finish();
  return terms;
}

/// The standard deviation of what the sensor adds to q: its noise (uniform: b/√3; sinusoid: ε/√2, its RMS)
/// and its quantization, r/√12 (the error of a truncating quantizer, uniform over one count), independent.
double measurement_std_of(const SensorOptions& s) {
  const MeasurementNoise& n = s.noise;
  const double random = n.kind == MeasurementNoise::Kind::kGaussian  ? n.scale
                        : n.kind == MeasurementNoise::Kind::kUniform ? n.scale / std::sqrt(3.0)
                                                                     : 0.0;
  const double r = s.quantization.resolution;
  return std::sqrt(random * random + 0.5 * n.sine_amplitude * n.sine_amplitude + r * r / 12.0);
}

/// A knowledge key the rule `rule` of estimator `name` needs: its error names the rule, the key and its path.
JsonInputError missing_knowledge(const JsonObjectReader& r, std::string_view key, const std::string& rule,
                                 const std::string& name, const std::string& reads) {
  return JsonInputError(r.child_path(std::string(key)),
                        "missing; the \"" + rule + "\" rule of " + name + " needs it (it reads " + reads + ")");
}

/// {"rule": "default", what the scenario knows...}: the estimator's parameters by its tuning rule
/// (estimators/tuning_rules.h), with δ from the sampling and, unless given, the noise level from
/// the measurement section (so a sweep of the noise retunes every rule with it). The rule demands
/// the keys it needs (bench/registry/rule_knowledge.h); a key another rule reads is accepted, so one
/// knowledge block serves every estimator.
nlohmann::json params_by_rule(const std::string& name, const nlohmann::json& j, const SamplingOptions& sampling,
                              const std::string& path) {
  JsonObjectReader r(j, path);
  const std::string rule = r.choice("rule", {"default", "condition5"}, "");
  if (rule == "condition5") {
    // The super-twisting gains of condition (5) from f+ and q (gain_design.h), α = 3 f+.
    if (name != "super_twisting")
      throw JsonInputError(r.child_path("rule"), "\"condition5\" is a rule of super_twisting only");
    if (!r.has("f_plus")) throw missing_knowledge(r, "f_plus", rule, name, "f_plus; optional: q, lambda_safety");
    const double f_plus = r.positive_number("f_plus");
    const double q = r.number("q", 0.1);
    const double safety = r.number("lambda_safety", 1.1);
    r.finish();
    try {
      const SuperTwistingGains g = design_gains_condition5(f_plus, q, safety);
      return {{"alpha", g.alpha}, {"lambda", g.lambda}};
    } catch (const std::invalid_argument& e) {
      throw JsonInputError(path, e.what());
    }
  }
  require_known_estimator(name, path.substr(0, path.rfind('.')) + ".name");
  const RuleKnowledge needs = rule_knowledge(name);
  ScenarioKnowledge k;
  k.delta = sampling.delta;
  k.noise_std = measurement_std_of(sampling.sensor);
  for (const KnowledgeKey& key : knowledge_keys()) {
    const std::string key_name(key.name);
    if (!r.optional(key_name)) {  // marked read: a misspelt key is then told its "did you mean"
      if (std::find(needs.required.begin(), needs.required.end(), key.name) != needs.required.end())
        throw missing_knowledge(r, key.name, rule, name, describe_rule_knowledge(needs));
      continue;
    }
    k.*key.field = key.zero_allowed ? r.non_negative_number(key_name, 0.0) : r.positive_number(key_name);
  }
  r.finish();
  try {
    return tuned_params(name, k);
  } catch (const std::invalid_argument& e) {
    throw JsonInputError(path, e.what());
  }
}

/// "measurement": {"noise": {...}, "quantization": {...}, "delay_samples": d, "jitter": J, "faults": {...}}.
SensorOptions read_sensor(const nlohmann::json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  SensorOptions s;
  if (const nlohmann::json* n = r.optional("noise")) {
    JsonObjectReader nr(*n, r.child_path("noise"));
    const std::string kind = nr.choice("kind", kind_names(noise_kinds()), "");
    if (kind == "gaussian") s.noise = MeasurementNoise::gaussian(nr.positive_number("std"));
    if (kind == "uniform") s.noise = MeasurementNoise::uniform(nr.positive_number("bound"));
    if (kind == "sinusoidal") {
      s.noise = MeasurementNoise::sinusoid(nr.positive_number("amplitude"), nr.number("frequency"));
      s.noise.sine_phase_step = nr.number("phase_step", 0.0);
    }
    nr.finish();
    validated_at(s.noise, r.child_path("noise"));
  }
  if (const nlohmann::json* q = r.optional("quantization")) {
    JsonObjectReader qr(*q, r.child_path("quantization"));
    if (qr.has("counts_per_revolution") == qr.has("resolution")) {
      throw JsonInputError(qr.path(), "expected exactly one of \"counts_per_revolution\" and \"resolution\"");
    }
    s.quantization = qr.has("resolution")
                         ? EncoderQuantization{qr.positive_number("resolution")}
                         : EncoderQuantization::counts_per_revolution(qr.positive_number("counts_per_revolution"));
    qr.finish();
  }
  s.delay_samples = static_cast<int>(r.integer("delay_samples", 0, 0, 1000000));
  s.jitter_fraction = r.non_negative_number("jitter", 0.0);
  if (const nlohmann::json* f = r.optional("faults")) {
    JsonObjectReader fr(*f, r.child_path("faults"));
    s.faults.probability = fr.number("probability");
    if (s.faults.probability < 0.0 || s.faults.probability > 1.0) {
      throw JsonInputError(fr.child_path("probability"),
                           "expected a probability in [0, 1], got " + describe_value(s.faults.probability));
    }
    const std::string kind = fr.choice("kind", {"nan", "inf", "spike"}, "nan");
    s.faults.kind = kind == "nan"   ? MeasurementFaults::Kind::kNaN
                    : kind == "inf" ? MeasurementFaults::Kind::kInf
                                    : MeasurementFaults::Kind::kSpike;
    if (s.faults.kind == MeasurementFaults::Kind::kSpike) {
      s.faults.spike_magnitude = fr.positive_number("spike_magnitude", s.faults.spike_magnitude);
    }
    fr.finish();
  }
  r.finish();
  return validated_at(s, path);
}

/// One joint's disturbance: {"enters_as": "force" | "acceleration", "terms": [...]}, or the first form,
/// {"bias": b, "amplitude": a, "frequency": ω}: Δ(t) = b + a sin(ω t) as a force.
JointDisturbance read_joint_disturbance(const nlohmann::json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  JointDisturbance d;
  if (!r.has("terms") && !r.has("enters_as")) {
    d.terms = {DisturbanceTerm::constant(r.number("bias", 0.0)),
               DisturbanceTerm::sinusoid(r.non_negative_number("amplitude", 0.0), r.number("frequency", 0.0))};
    r.finish();
    return d;
  }
  d.as_acceleration = r.choice("enters_as", {"force", "acceleration"}, "force") == "acceleration";
  d.terms = read_disturbance_terms(r.required("terms"), r.child_path("terms"));
  r.finish();
  return d;
}

/// "disturbance": one joint's disturbance (every joint), or an array of one per joint (input_disturbance.h).
InputDisturbance read_disturbance(const nlohmann::json& j, const std::string& path) {
  InputDisturbance d;
  if (j.is_array()) {
    if (j.empty()) throw JsonInputError(path, "expected one disturbance per joint, got an empty array");
    for (std::size_t i = 0; i < j.size(); ++i) {
      d.joints.push_back(read_joint_disturbance(j[i], path + "[" + std::to_string(i) + "]"));
    }
  } else {
    d.joints.push_back(read_joint_disturbance(j, path));
  }
  return validated_at(d, path);
}

std::vector<double> read_vector(JsonObjectReader& r, const std::string& key) {
  const nlohmann::json& v = r.required(key);
  if (!v.is_array() || v.empty()) throw JsonInputError(r.child_path(key), "expected a non-empty array of numbers");
  return r.numbers(key, v.size());
}

/// "initial_estimate": "zero", "measured" or {"q": [...], "qdot": [...]}.
InitialEstimateSpec read_initial_estimate(JsonObjectReader& e) {
  InitialEstimateSpec s;
  s.path = e.child_path("initial_estimate");
  const nlohmann::json* j = e.optional("initial_estimate");
  if (!j) return s;
  if (j->is_object()) {
    JsonObjectReader r(*j, s.path);
    s.kind = InitialEstimateSpec::Kind::kGiven;
    s.q = read_vector(r, "q");
    s.qdot = read_vector(r, "qdot");
    r.finish();
    return s;
  }
  if (!j->is_string()) {
    throw JsonInputError(s.path,
                         "expected \"zero\", \"measured\" or {\"q\": [...], \"qdot\": [...]}, got " + json_snippet(*j));
  }
  s.kind = e.choice("initial_estimate", {"zero", "measured"}, "zero") == "measured"
               ? InitialEstimateSpec::Kind::kMeasured
               : InitialEstimateSpec::Kind::kZero;
  return s;
}

/// "window": [t0, t1] with 0 <= t0 < t1 <= duration.
std::pair<double, double> read_window(JsonObjectReader& metrics, double duration) {
  const std::string path = metrics.child_path("window");
  const std::vector<double> w = metrics.numbers("window", 2);
  if (!(w[0] >= 0.0 && w[0] < w[1] && w[1] <= duration)) {
    throw JsonInputError(path, "expected [t0, t1] with 0 <= t0 < t1 <= the duration " + describe_value(duration) +
                                   ", got [" + describe_value(w[0]) + ", " + describe_value(w[1]) + "]");
  }
  return {w[0], w[1]};
}

/// The top-level keys of a scenario: its sections. Any other key is an error (with a "did you mean").
constexpr const char* kScenarioKeys[] = {
    "schema",        "name",       "description", "seeds",       "units",       "traces",  "identification", "plant",
    "initial_state", "controller", "sampling",    "measurement", "disturbance", "metrics", "estimators",     "sweep"};

}  // namespace

CaseSpec parse_case(const nlohmann::json& scenario, const std::string& prefix) {
  JsonErrorList errors(JsonErrorList::Mode::kStopAtFirst);
  return parse_case(scenario, prefix, errors);
}

CaseSpec parse_case(const nlohmann::json& scenario, const std::string& prefix, JsonErrorList& errors) {
  CaseSpec c;
  JsonObjectReader top(scenario, prefix);
  // Every section is marked read first, so that one left unread after an error is not also an unknown key.
  // seeds, units and traces are read by parse_scenario; identification is the record of `run --identification`
  // (bench/identification/identification_source.h): what was applied is already in the estimators.
  for (const char* key : kScenarioKeys) top.optional(key);
  errors.check("schema", [&] { top.string("schema"); });
  errors.check("name", [&] { top.string("name"); });
  errors.check("description", [&] { top.string("description", ""); });

  c.plant_path = top.child_path("plant");
  errors.check("plant", [&] { c.plant = top.required("plant"); });

  c.initial_state_path = top.child_path("initial_state");
  errors.check("initial_state", [&] {
    JsonObjectReader x0 = top.object("initial_state");
    c.q0 = read_vector(x0, "q");
    c.qdot0 = read_vector(x0, "qdot");
    x0.finish();
  });

  c.controller_path = top.child_path("controller");
  errors.check("controller", [&] {
    c.controller = top.required("controller");
    JsonObjectReader ctrl(c.controller, c.controller_path);
    c.feedback = ctrl.choice("feedback", {"true_state", "estimate"}, "true_state") == "estimate"
                     ? ControllerFeedback::kEstimate
                     : ControllerFeedback::kTrueState;
  });

  errors.check("sampling", [&] {
    JsonObjectReader sampling = top.object("sampling");
    c.sampling.delta = sampling.positive_number("delta");
    c.sampling.duration = sampling.positive_number("duration");
    c.sampling.truth.max_substep = sampling.positive_number("truth_max_substep", c.sampling.truth.max_substep);
    c.sampling.truth.min_substeps =
        static_cast<int>(sampling.integer("truth_min_substeps", c.sampling.truth.min_substeps, 1, 10000));
    sampling.finish();
  });
  if (const nlohmann::json* m = top.optional("measurement")) {
    errors.check("measurement", [&] { c.sampling.sensor = read_sensor(*m, top.child_path("measurement")); });
  }
  c.disturbance_path = top.child_path("disturbance");
  if (const nlohmann::json* d = top.optional("disturbance")) {
    errors.check("disturbance", [&] { c.sampling.disturbance = read_disturbance(*d, c.disturbance_path); });
  }
  errors.check("sampling", {"measurement", "disturbance"}, [&] {
    try {
      c.sampling.validate();
    } catch (const std::invalid_argument& e) {
      throw JsonInputError(top.child_path("sampling"), e.what());
    }
  });

  c.min_dwell = 0.1 * c.sampling.duration;
  if (const nlohmann::json* m = top.optional("metrics")) {
    // The window and the accuracy window's start are times of the run, checked against its duration.
    errors.check("metrics", {"sampling"}, [&] {
      JsonObjectReader metrics(*m, top.child_path("metrics"));
      c.position_band = metrics.positive_number("position_band", c.position_band);
      c.velocity_band = metrics.positive_number("velocity_band", c.velocity_band);
      c.min_dwell = metrics.non_negative_number("min_dwell", c.min_dwell);
      if (metrics.has("accuracy_window_start")) {
        const double start = metrics.non_negative_number("accuracy_window_start", 0.0);
        if (start >= c.sampling.duration) {
          throw JsonInputError(metrics.child_path("accuracy_window_start"), "expected a time before the duration " +
                                                                                describe_value(c.sampling.duration) +
                                                                                ", got " + describe_value(start));
        }
        c.accuracy_window_start = start;
      }
      if (metrics.has("window")) c.window = read_window(metrics, c.sampling.duration);
      metrics.finish();
    });
  }

  const std::string list_path = top.child_path("estimators");
  const nlohmann::json* list = nullptr;
  errors.check("estimators", [&] {
    list = &top.required("estimators");
    if (!list->is_array() || list->empty()) {
      list = nullptr;
      throw JsonInputError(list_path,
                           "expected a non-empty array of estimators, e.g. [{\"name\": \"super_twisting\", ...}]");
    }
  });
  std::set<std::string> labels;
  for (std::size_t i = 0; list && i < list->size(); ++i) {
    const std::string section = "estimators[" + std::to_string(i) + "]";
    errors.check(section, [&] {
      const std::string path = list_path + "[" + std::to_string(i) + "]";
      JsonObjectReader e((*list)[i], path);
      EstimatorSpec spec;
      spec.name = e.string("name");
      spec.label = e.string("label", spec.name);
      if (spec.label.empty()) {
        throw JsonInputError(e.child_path("label"),
                             "empty label; give the estimator a name for its rows, or leave "
                             "\"label\" out to use its name");
      }
      spec.params = e.has("params") ? e.required("params") : nlohmann::json::object();
      if (spec.params.is_object() && spec.params.contains("rule")) {
        // The scheme's options are not gains: they pass through a rule unchanged.
        nlohmann::json rule = spec.params;
        nlohmann::json scheme = nlohmann::json::object();
        for (const std::string& key : scheme_option_keys(spec.name)) {
          if (rule.contains(key)) {
            scheme[key] = rule[key];
            rule.erase(key);
          }
        }
        spec.params = params_by_rule(spec.name, rule, c.sampling, e.child_path("params"));
        spec.params.update(scheme);
      }
      spec.model_terms = read_model_terms(e.optional("model"), e.child_path("model"), spec);
      spec.initial_estimate = read_initial_estimate(e);
      spec.path = path;
      spec.section = section;
      e.finish();
      if (!labels.insert(spec.label).second) {
        throw JsonInputError(path + ".label",
                             "duplicate label \"" + spec.label + "\"; give each estimator its own label");
      }
      c.estimators.push_back(std::move(spec));
    });
  }
  errors.check("top_level", [&] { top.finish(); });
  return c;
}

namespace {

/// A signal plant takes no input and no disturbance (q(t) is the signal), and its truth starts on the signal.
void check_signal_case(const SignalPlant& signal, const CaseSpec& spec) {
  if (spec.controller.at("type") != "none") {
    throw JsonInputError(spec.controller_path + ".type", "a signal plant takes no input; give {\"type\": \"none\"}");
  }
  if (!spec.sampling.disturbance.joints.empty()) {
    throw JsonInputError(spec.disturbance_path,
                         "a signal plant takes no disturbance (q(t) is the signal); add the terms to plant.terms");
  }
  try {
    signal.check_initial_state(0.0, Vec<1>(spec.q0[0]), Vec<1>(spec.qdot0[0]));
  } catch (const std::invalid_argument& e) {
    throw JsonInputError(spec.initial_state_path, e.what());
  }
}

}  // namespace

void check_case(const CaseSpec& spec) {
  JsonErrorList errors(JsonErrorList::Mode::kStopAtFirst);
  check_case(spec, errors);
}

void check_case(const CaseSpec& spec, JsonErrorList& errors) {
  errors.check("plant", [&] {
    visit_plant(spec.plant, spec.plant_path, [&](const auto& plant) {
      using Plant = std::decay_t<decltype(plant)>;
      constexpr int N = Plant::kDim;
      errors.check("controller", [&] { make_controller(spec.controller, spec.controller_path, plant); });
      errors.check("initial_state", [&] { initial_state<N>(spec); });
      if constexpr (std::is_same_v<Plant, SignalPlant>) {
        errors.check("plant", {"controller", "initial_state", "disturbance"}, [&] { check_signal_case(plant, spec); });
      }
      errors.check("disturbance", [&] {
        const std::size_t disturbed_joints = spec.sampling.disturbance.joints.size();
        if (disturbed_joints > 1 && disturbed_joints != static_cast<std::size_t>(N)) {
          throw JsonInputError(spec.disturbance_path, "expected one disturbance for every joint or an array of " +
                                                          std::to_string(N) + " (one per joint), got " +
                                                          std::to_string(disturbed_joints));
        }
      });
      for (const EstimatorSpec& e : spec.estimators) {
        errors.check(e.section, [&] {
          make_estimator(e.name, e.params, model_of(plant, e), spec.sampling.delta, e.path);
          initial_estimate_of<N>(e, Vec<N>::Zero());
        });
      }
    });
  });
}

}  // namespace stobench
