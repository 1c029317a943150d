#include "bench/identification/identification_source.h"

#include <optional>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <vector>

#include "bench/io/json_reader.h"
#include "bench/registry/plant_registry.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

/// What the file gives for one joint.
struct IdentifiedJoint {
  double coulomb = 0.0;
  double viscous = 0.0;
  double inertia = 0.0;
  bool inertia_fitted = false;
  double f_plus = 0.0;
  double velocity_range = 0.0;
  double acceleration_bound = 0.0;
  struct Gains {
    double alpha = 0.0, lambda = 0.0, margin = 0.0;
    bool satisfied = false;
  };
  std::optional<Gains> condition5, levant;
};

struct IdentifiedModel {
  std::string source;  ///< "FILE: $"
  bool nominal_viscous = true;
  double k_sigma = 0.0;
  double q = 0.0;
  std::vector<IdentifiedJoint> joints;
};

double non_negative(JsonObjectReader& r, const std::string& key) {
  const double v = r.number(key);
  if (v < 0.0) throw JsonInputError(r.child_path(key), "expected a number >= 0, got " + describe_value(v));
  return v;
}

/// parameters.NAME.value, and whether it was fitted.
std::pair<double, bool> parameter(JsonObjectReader& parameters, const std::string& name) {
  JsonObjectReader p = parameters.object(name);
  const double value = name == "inertia" ? p.positive_number("value") : non_negative(p, "value");
  return {value, p.boolean("fitted", true)};
}

IdentifiedJoint read_joint(const nlohmann::json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  IdentifiedJoint out;
  JsonObjectReader parameters = r.object("parameters");
  out.coulomb = parameter(parameters, "coulomb").first;
  out.viscous = parameter(parameters, "viscous").first;
  std::tie(out.inertia, out.inertia_fitted) = parameter(parameters, "inertia");
  JsonObjectReader f = r.object("f_plus");
  out.f_plus = f.positive_number("value");
  out.velocity_range = non_negative(f, "velocity_range");
  out.acceleration_bound = f.has("acceleration_bound") ? f.positive_number("acceleration_bound") : 0.0;
  const nlohmann::json& gains = r.required("gains");
  if (!gains.is_array()) throw JsonInputError(r.child_path("gains"), "expected an array of gain recommendations");
  for (std::size_t i = 0; i < gains.size(); ++i) {
    JsonObjectReader g(gains[i], r.child_path("gains") + "[" + std::to_string(i) + "]");
    const std::string rule = g.choice("rule", {"condition5", "levant"}, "");
    IdentifiedJoint::Gains values{.alpha = g.positive_number("alpha"), .lambda = g.positive_number("lambda")};
    JsonObjectReader check = g.object("condition5");
    values.margin = check.number("margin");
    values.satisfied = check.boolean("satisfied", false);
    (rule == "condition5" ? out.condition5 : out.levant) = values;
  }
  return out;
}

IdentifiedModel read_identification(const nlohmann::json& doc, const std::string& file) {
  IdentifiedModel m;
  m.source = file + ": $";
  JsonObjectReader top(doc, m.source);
  const std::string schema = top.string("schema");
  if (schema != kIdentificationSchema) {
    throw JsonInputError(top.child_path("schema"), "expected \"" + std::string(kIdentificationSchema) + "\", got \"" +
                                                       schema + "\" (an identification file of `stobench identify`)");
  }
  JsonObjectReader results = top.object("results");
  JsonObjectReader options = results.object("options");
  m.nominal_viscous = options.boolean("nominal_viscous", true);
  m.k_sigma = non_negative(options, "k_sigma");
  m.q = options.positive_number("q");
  const nlohmann::json& joints = results.required("joints");
  const std::string joints_path = results.child_path("joints");
  if (!joints.is_array() || joints.empty()) throw JsonInputError(joints_path, "expected a non-empty array of joints");
  for (std::size_t j = 0; j < joints.size(); ++j) {
    m.joints.push_back(read_joint(joints[j], joints_path + "[" + std::to_string(j) + "]"));
  }
  return m;
}

/// value(j) of every joint j: a number for one joint, an array for several (the estimators and
/// the model read either).
template <class Fn>
nlohmann::json per_joint(const IdentifiedModel& m, Fn value) {
  if (m.joints.size() == 1) return value(0);
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t j = 0; j < m.joints.size(); ++j) a.push_back(value(j));
  return a;
}

/// The super-twisting estimator at `estimator` (its label `label`) gets the file's gains and model.
nlohmann::json apply_to_observer(nlohmann::json& estimator, const std::string& estimator_path, const IdentifiedModel& m,
                                 const std::string& rule, const std::string& label) {
  std::vector<IdentifiedJoint::Gains> gains;
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    const auto& g = rule == "levant" ? m.joints[j].levant : m.joints[j].condition5;
    if (!g) {
      throw JsonInputError(m.source + ".results.joints[" + std::to_string(j) + "].gains",
                           "has no \"" + rule + "\" recommendation");
    }
    gains.push_back(*g);
  }
  estimator["params"] = {{"alpha", per_joint(m, [&](std::size_t j) { return gains[j].alpha; })},
                         {"lambda", per_joint(m, [&](std::size_t j) { return gains[j].lambda; })}};

  nlohmann::json& model = estimator["model"];
  if (!model.is_null() && !model.is_object()) throw JsonInputError(estimator_path + ".model", "expected an object");
  nlohmann::json& mismatch = model["mismatch"];
  if (!mismatch.is_null() && !mismatch.is_object()) {
    throw JsonInputError(estimator_path + ".model.mismatch", "expected an object");
  }
  if (mismatch.is_object() && mismatch.contains("parameter_fraction") && mismatch["parameter_fraction"] != 0) {
    throw JsonInputError(estimator_path + ".model.mismatch.parameter_fraction",
                         "would scale the identified model; remove it where the identification gives the model");
  }
  // The f+ of the file holds for exactly this model (friction_identification.h): J and σ2 q̇
  // known, the dry part unknown.
  model["viscous_friction"] = m.nominal_viscous;
  model["dry_friction"] = false;
  mismatch["friction"] = per_joint(m, [&](std::size_t j) {
    return nlohmann::json{
        {"law", "coulomb_viscous"}, {"coulomb", m.joints[j].coulomb}, {"viscous", m.joints[j].viscous}};
  });
  const bool inertia = m.joints.size() == 1 && m.joints.front().inertia_fitted;
  if (inertia) {
    mismatch["inertia"] = m.joints.front().inertia;
  } else {
    mismatch.erase("inertia");
  }

  nlohmann::json record = {{"estimator", label},
                           {"rule", rule},
                           {"f_plus", per_joint(m, [&](std::size_t j) { return m.joints[j].f_plus; })},
                           {"k_sigma", m.k_sigma},
                           {"velocity_range", per_joint(m, [&](std::size_t j) { return m.joints[j].velocity_range; })},
                           {"q", m.q},
                           {"condition5_margin", per_joint(m, [&](std::size_t j) { return gains[j].margin; })},
                           {"condition5_satisfied", per_joint(m, [&](std::size_t j) { return gains[j].satisfied; })}};
  record["model"] = {{"friction", mismatch["friction"]}, {"inertia", inertia ? mismatch["inertia"] : nlohmann::json()}};
  return record;
}

/// Levant's differentiator at `estimator` gets L = the largest |q̈| along the log, per joint.
nlohmann::json apply_to_differentiator(nlohmann::json& estimator, const IdentifiedModel& m, const std::string& label) {
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    if (!(m.joints[j].acceleration_bound > 0.0)) {
      throw JsonInputError(m.source + ".results.joints[" + std::to_string(j) + "].f_plus.acceleration_bound",
                           "missing; Levant's differentiator needs the log's largest |q''| (identify again with this "
                           "stobench)");
    }
  }
  const nlohmann::json bound = per_joint(m, [&](std::size_t j) { return m.joints[j].acceleration_bound; });
  estimator["params"] = {{"lipschitz_bound", bound}};
  return {{"estimator", label}, {"rule", "levant_differentiator"}, {"lipschitz_bound", bound}};
}

}  // namespace

IdentificationUse parse_identification_use(const std::string& text) {
  IdentificationUse use;
  const std::size_t eq = text.rfind('=');
  use.file = text.substr(0, eq);
  if (eq != std::string::npos) {
    use.label = text.substr(eq + 1);
    const std::size_t colon = use.label.rfind(':');
    if (colon != std::string::npos) {
      const std::string rule = use.label.substr(colon + 1);
      if (rule != "condition5" && rule != "levant") {
        throw std::invalid_argument("--identification " + text + ": unknown rule \"" + rule +
                                    "\"; expected FILE[=LABEL[:condition5|levant]]");
      }
      use.rule = rule;
      use.label.resize(colon);
    }
    if (use.label.empty()) {
      throw std::invalid_argument("--identification " + text + ": empty label; expected FILE[=LABEL[:RULE]]");
    }
  }
  if (use.file.empty())
    throw std::invalid_argument("--identification " + text + ": no file; expected FILE[=LABEL[:RULE]]");
  return use;
}

nlohmann::json apply_identification(nlohmann::json scenario, const std::string& scenario_source,
                                    const nlohmann::json& identification, const IdentificationUse& use) {
  const IdentifiedModel m = read_identification(identification, use.file);
  const std::string root = scenario_source + ": $";
  if (!scenario.is_object() || !scenario.contains("plant")) throw JsonInputError(root + ".plant", "missing");
  const int dim = visit_plant(scenario["plant"], root + ".plant",
                              [](const auto& plant) { return std::decay_t<decltype(plant)>::kDim; });
  if (static_cast<int>(m.joints.size()) != dim) {
    throw JsonInputError(m.source + ".results.joints", std::to_string(m.joints.size()) +
                                                           " joint(s) identified, but the plant of " + scenario_source +
                                                           " has " + std::to_string(dim));
  }
  nlohmann::json* list =
      scenario.contains("estimators") && scenario["estimators"].is_array() ? &scenario["estimators"] : nullptr;
  if (!list) throw JsonInputError(root + ".estimators", "expected an array of estimators");
  std::vector<std::string> labels;
  nlohmann::json records = nlohmann::json::array();
  for (std::size_t i = 0; i < list->size(); ++i) {
    nlohmann::json& e = (*list)[i];
    if (!e.is_object() || !e.contains("name") || !e["name"].is_string()) continue;
    const std::string name = e["name"].get<std::string>();
    const nlohmann::json& l = e.contains("label") ? e["label"] : e["name"];
    const std::string label = l.is_string() ? l.get<std::string>() : name;
    labels.push_back(label);
    const bool named = use.label.empty() ? (name == "super_twisting" || name == "levant") : label == use.label;
    if (!named) continue;
    const std::string path = root + ".estimators[" + std::to_string(i) + "]";
    nlohmann::json record;
    if (name == "super_twisting") {
      record = apply_to_observer(e, path, m, use.rule.empty() ? "condition5" : use.rule, label);
    } else if (name == "levant" && use.rule.empty()) {
      record = apply_to_differentiator(e, m, label);
    } else {
      throw JsonInputError(path + ".name", "\"" + name + "\": an identification gives the gains of super_twisting " +
                                               "(condition5 or levant rule) and of levant (no rule), not of " + name +
                                               (use.rule.empty() ? "" : " with rule " + use.rule));
    }
    record["file"] = use.file;
    records.push_back(std::move(record));
  }
  if (records.empty()) {
    std::string message = use.label.empty() ? "has no super_twisting or levant estimator to take the identification"
                                            : "has no estimator labelled \"" + use.label + "\"";
    if (!use.label.empty()) {
      if (auto near = closest_match(use.label, labels)) message += " (did you mean \"" + *near + "\"?)";
    }
    throw JsonInputError(root + ".estimators", message + " (--identification " + use.file + ")");
  }
  nlohmann::json& applied = scenario["identification"];
  if (applied.is_null()) applied = nlohmann::json::array();
  if (!applied.is_array())
    throw JsonInputError(root + ".identification", "expected an array (the record of run --identification)");
  for (nlohmann::json& r : records) applied.push_back(std::move(r));
  return scenario;
}

}  // namespace stobench
