#pragma once
// Plants, friction laws and controllers by name, from a scenario's JSON: visit_plant parses a
// plant (its family and its friction law) and calls a generic function with the concrete plant
// type, so everything downstream is compiled per plant.
//
// To keep the instantiations few, the estimators' model family is fixed per plant family: the
// observers are built on the plant with viscous + Coulomb friction (coulomb_twin), whatever the
// plant's law. A Stribeck or LuGre plant is thus observed through Coulomb friction at its Coulomb
// level Fc and viscous coefficient σ2 (the paper's model class), unless the estimator's
// "model.mismatch.friction" gives other levels; the estimator types are instantiated once per
// plant family, and only the truth simulation once per (family, law).

#include <algorithm>
#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bench/io/json_reader.h"
#include "bench/registry/any_controller.h"
#include "bench/registry/input_catalogue.h"
#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/lugre_friction.h"
#include "stobench/plants/mass_spring.h"
#include "stobench/plants/nominal_model.h"
#include "stobench/plants/pendulum.h"
#include "stobench/plants/signal_plant.h"
#include "stobench/plants/stick_slip_rig.h"
#include "stobench/plants/stribeck_friction.h"
#include "stobench/plants/two_link_arm.h"

namespace stobench {

inline std::vector<std::pair<std::string, std::string>> plant_catalogue() {
  return {{"pendulum", "the paper's pendulum (Section 4) with viscous + Coulomb friction (optional stiction), n = 1"},
          {"mass_spring", "a mass on a spring to ground with joint friction (any law): a stick-slip oscillator, n = 1"},
          {"stick_slip_rig", "a mass pulled through a spring at constant velocity: the classic stick-slip rig, n = 1"},
          {"two_link_arm", "a two-link planar arm in a vertical plane with per-joint friction (any law), n = 2"},
          {"signal",
           "q(t) = a sum of terms (constant, sinusoid, ramp), its derivatives exact; estimators run with a "
           "zero model and controller none, n = 1"}};
}

inline std::vector<std::pair<std::string, std::string>> friction_law_catalogue() {
  return {{"coulomb_viscous", "Fc sign(v) + b v, with optional stiction Fs >= Fc at rest"},
          {"stribeck", "g(v) sign(v) + s2 v, g(v) = Fc + (Fs - Fc) exp(-|v/vs|^shape)"},
          {"lugre", "LuGre dynamic friction (Canudas de Wit et al. 1995): bristle state z, F = s0 z + s1 z' + s2 v"}};
}

inline std::vector<std::pair<std::string, std::string>> controller_catalogue() {
  return {{"twisting", "the paper's twisting controller, -r1 sign(q - qd) - r2 sign(qdot - qdot_d), qd = a sin(w t)"},
          {"tracking", "PD or computed-torque tracking of qd = a sin(w t) (law: \"pd\" | \"computed_torque\")"},
          {"step", "open loop u = u0 + A [t >= t0]"},
          {"chirp", "open loop u = A sin(2 pi (f0 t + (f1 - f0) t^2 / (2 T))), a linear frequency sweep"},
          {"multisine", "open loop u = sum A_i sin(2 pi f_i t + phi_i), Schroeder phases by default"},
          {"none", "no input, u = 0 (e.g. the driven stick-slip rig)"}};
}

/// Re-raises a plant's, law's or option's own validation error at its JSON path.
template <class T>
const T& validated_at(const T& value, const std::string& path) {
  try {
    value.validate();
  } catch (const std::invalid_argument& e) {
    throw JsonInputError(path, e.what());
  }
  return value;
}

// --- Friction laws -----------------------------------------------------------------------------

inline CoulombViscousFriction read_law(JsonObjectReader& r, const CoulombViscousFriction& d) {
  return {.coulomb = r.non_negative_number("coulomb", d.coulomb),
          .viscous = r.non_negative_number("viscous", d.viscous),
          .static_friction = r.non_negative_number("static_friction", d.static_friction)};
}

inline StribeckFriction read_law(JsonObjectReader& r, const StribeckFriction& d) {
  return {.coulomb = r.non_negative_number("coulomb", d.coulomb),
          .static_friction = r.non_negative_number("static_friction", d.static_friction),
          .stribeck_velocity = r.positive_number("stribeck_velocity", d.stribeck_velocity),
          .viscous = r.non_negative_number("viscous", d.viscous),
          .shape = r.positive_number("shape", d.shape)};
}

inline LuGreFriction read_law(JsonObjectReader& r, const LuGreFriction& d) {
  return {.bristle_stiffness = r.positive_number("bristle_stiffness", d.bristle_stiffness),
          .bristle_damping = r.non_negative_number("bristle_damping", d.bristle_damping),
          .steady_state = read_law(r, d.steady_state)};
}

/// One friction object of law Law ("law" already dispatched on), validated at its path.
template <class Law>
Law read_friction(const nlohmann::json& j, const std::string& path, const Law& defaults) {
  JsonObjectReader r(j, path);
  r.optional("law");
  const Law law = read_law(r, defaults);
  r.finish();
  return validated_at(law, path);
}

/// The law named by j["law"] (default "coulomb_viscous"), among allowed.
inline std::string friction_law_name(const nlohmann::json& j, const std::string& path,
                                     const std::vector<std::string>& allowed) {
  if (!j.is_object()) throw JsonInputError(path, "expected an object, e.g. {\"law\": \"stribeck\", ...}");
  if (!j.contains("law")) return "coulomb_viscous";
  JsonObjectReader r(j, path);
  return r.choice("law", allowed, "coulomb_viscous");
}

/// Calls f(law default) with a default-constructed law of the type named by name; the
/// Coulomb-viscous default is the plant's own.
template <class F>
decltype(auto) visit_law_type(const std::string& name, const CoulombViscousFriction& coulomb_default, F&& f) {
  if (name == "stribeck") return f(StribeckFriction{});
  if (name == "lugre") return f(LuGreFriction{});
  return f(coulomb_default);
}

/// The viscous + Coulomb law the estimators' model uses for a joint with this law.
inline CoulombViscousFriction coulomb_twin(const CoulombViscousFriction& f) { return f; }
inline CoulombViscousFriction coulomb_twin(const StribeckFriction& f) {
  return {.coulomb = f.coulomb, .viscous = f.viscous};
}
inline CoulombViscousFriction coulomb_twin(const LuGreFriction& f) { return coulomb_twin(f.steady_state); }

// --- The estimators' model family --------------------------------------------------------------

template <class L>
MassSpring coulomb_twin(const BasicMassSpring<L>& p) {
  return {p.mass, p.stiffness, coulomb_twin(p.joint_friction)};
}
template <class L>
StickSlipRig coulomb_twin(const BasicStickSlipRig<L>& p) {
  return {p.mass, p.stiffness, p.drive_velocity, p.drive_start, coulomb_twin(p.joint_friction)};
}
template <class L>
TwoLinkArm coulomb_twin(const BasicTwoLinkArm<L>& p) {
  TwoLinkArm t{p.mass1, p.mass2, p.length1, p.length2, p.center1, p.center2, p.inertia1, p.inertia2, p.gravity};
  for (std::size_t j = 0; j < 2; ++j) t.joint_friction[j] = coulomb_twin(p.joint_friction[j]);
  return t;
}
inline Pendulum coulomb_twin(const Pendulum& p) { return p; }
/// A signal is observed with a zero model: a unit mass with no force (q̈ = u = 0).
inline MassSpring coulomb_twin(const SignalPlant&) { return {.mass = 1.0, .stiffness = 0.0, .joint_friction = {}}; }

template <class Plant>
using ModelPlantOf = decltype(coulomb_twin(std::declval<const Plant&>()));

/// The friction of every joint, given as one object for all joints or an array of n objects.
template <class Plant>
auto with_joint_frictions(Plant p, const nlohmann::json& j, const std::string& path) {
  using Law = FrictionOf<Plant>;
  const auto read_joint = [&](int joint, const nlohmann::json& value, const std::string& at) {
    Law& law = friction_of(p, joint);
    law = read_friction<Law>(value, at, law);
  };
  if (j.is_array()) {
    if (j.size() != static_cast<std::size_t>(Plant::kDim)) {
      throw JsonInputError(path, "expected one friction object for all joints or an array of " +
                                     std::to_string(Plant::kDim) + ", got an array of " + std::to_string(j.size()));
    }
    for (int k = 0; k < Plant::kDim; ++k) {
      read_joint(k, j[static_cast<std::size_t>(k)], path + "[" + std::to_string(k) + "]");
    }
  } else {
    for (int k = 0; k < Plant::kDim; ++k) read_joint(k, j, path);
  }
  return p;
}

/// The physical parameters of each model plant by the names its plant's JSON gives them (visit_plant
/// reads the same names, describe() writes them): what "model.mismatch.parameters" may set.
inline std::vector<std::pair<std::string, double*>> named_parameters(Pendulum& p) {
  return {{"mass", &p.mass}, {"gravity", &p.gravity}, {"length", &p.length}, {"inertia", &p.inertia}};
}
inline std::vector<std::pair<std::string, double*>> named_parameters(MassSpring& p) {
  return {{"mass", &p.mass}, {"stiffness", &p.stiffness}};
}
inline std::vector<std::pair<std::string, double*>> named_parameters(StickSlipRig& p) {
  return {{"mass", &p.mass},
          {"stiffness", &p.stiffness},
          {"drive_velocity", &p.drive_velocity},
          {"drive_start", &p.drive_start}};
}
inline std::vector<std::pair<std::string, double*>> named_parameters(TwoLinkArm& p) {
  return {{"mass1", &p.mass1},       {"mass2", &p.mass2},       {"length1", &p.length1},
          {"length2", &p.length2},   {"center1", &p.center1},   {"center2", &p.center2},
          {"inertia1", &p.inertia1}, {"inertia2", &p.inertia2}, {"gravity", &p.gravity}};
}

/// The model plant with the values of "model.mismatch.parameters" in place ({"mass1": 1.0,
/// "length1": 1.0}), named as the true plant names its own parameters (the signal plant has none);
/// an unknown name is refused with the known ones.
template <class Plant, class ModelPlant>
ModelPlant with_model_parameters(const Plant& plant, ModelPlant model, const nlohmann::json& values,
                                 const std::string& path) {
  const nlohmann::json description = plant.describe();
  std::vector<std::pair<std::string, double*>> known;
  std::vector<std::string> names;
  for (const auto& [name, field] : named_parameters(model)) {
    if (!description.contains(name)) continue;
    known.emplace_back(name, field);
    names.push_back(name);
  }
  if (!values.is_object()) {
    throw JsonInputError(path, "expected an object of the model's parameter values, e.g. {\"" +
                                   (names.empty() ? std::string("mass") : names.front()) + "\": 1.0}, got " +
                                   json_snippet(values));
  }
  for (const auto& item : values.items()) {
    // Named, not a structured binding: clang 14 does not let a lambda capture a binding.
    const std::string& name = item.key();
    const nlohmann::json& value = item.value();
    const auto it = std::find_if(known.begin(), known.end(), [&](const auto& k) { return k.first == name; });
    if (it == known.end()) {
      std::string message =
          "unknown parameter \"" + name + "\" of the " + description.at("plant").get<std::string>() + " plant";
      if (auto near = closest_match(name, names)) message += " (did you mean \"" + *near + "\"?)";
      std::string list;
      for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
      throw JsonInputError(path + "." + name, message + "; its parameters: " + (list.empty() ? "none" : list));
    }
    *it->second = read_number(value, path + "." + name);
  }
  return validated_at(model, path);
}

/// The model plant with its inertia set to J ("model.mismatch.inertia", e.g. an identified J):
/// the pendulum's inertia, the mass of a mass-spring or of the stick-slip rig. The arm's mass
/// matrix depends on q through several parameters, so one number cannot set it.
template <MechanicalPlant Plant>
Plant with_model_inertia(Plant p, double j, const std::string& path) {
  if constexpr (SingleJointPlant<Plant>) {
    p.*Plant::kInertia = j;
    return p;
  } else {
    throw JsonInputError(path, "the " + p.describe().at("plant").template get<std::string>() +
                                   " plant's mass matrix M(q) is not one number; give the inertia for a "
                                   "one-joint plant only");
  }
}

/// What "model.mismatch" puts in place of the model plant's own values, before its parameter fraction
/// scales them all.
struct ModelOverrides {
  nlohmann::json parameters;  ///< {"name": value} by the plant's parameter names (null: none)
  std::string parameters_path;
  nlohmann::json friction;  ///< Coulomb-viscous levels, one object or an array of n (null: the plant's)
  std::string friction_path;
  std::optional<double> inertia;  ///< a one-joint plant's inertia (null: the plant's)
  std::string inertia_path;
};

/// The estimator's nominal model of plant: its Coulomb twin, with the named parameters, the friction
/// levels (one object or an array of n, coulomb_viscous) and the inertia of the overrides when given,
/// scaled by the mismatch's parameter fraction (nominal_model.h).
template <class Plant>
PlantNominalModel<ModelPlantOf<Plant>> estimator_model(const Plant& plant, const NominalTerms& terms,
                                                       const ModelMismatch& mismatch, const ModelOverrides& overrides) {
  ModelPlantOf<Plant> twin = coulomb_twin(plant);
  if (!overrides.parameters.is_null()) {
    twin = with_model_parameters(plant, twin, overrides.parameters, overrides.parameters_path);
  }
  const nlohmann::json& mismatch_friction = overrides.friction;
  const std::string& friction_path = overrides.friction_path;
  if (!mismatch_friction.is_null()) {
    const auto check_law = [&](const nlohmann::json& f, const std::string& at) {
      friction_law_name(f, at, {"coulomb_viscous"});
    };
    if (mismatch_friction.is_array()) {
      for (std::size_t k = 0; k < mismatch_friction.size(); ++k) {
        check_law(mismatch_friction[k], friction_path + "[" + std::to_string(k) + "]");
      }
    } else {
      check_law(mismatch_friction, friction_path);
    }
    twin = with_joint_frictions(twin, mismatch_friction, friction_path);
  }
  if (overrides.inertia) twin = with_model_inertia(twin, *overrides.inertia, overrides.inertia_path);
  return mismatched_nominal_model(twin, terms, mismatch);
}

// --- Plants ------------------------------------------------------------------------------------

/// Calls f(plant) with the plant named by plant_json["type"] and its friction law.
template <class F>
decltype(auto) visit_plant(const nlohmann::json& plant_json, const std::string& path, F&& f) {
  JsonObjectReader r(plant_json, path);
  std::vector<std::string> names;
  for (const auto& [name, line] : plant_catalogue()) names.push_back(name);
  const std::string type = r.choice("type", names, "");
  const nlohmann::json* friction = r.optional("friction");
  const std::string friction_path = r.child_path("friction");
  std::vector<std::string> laws;
  for (const auto& [name, line] : friction_law_catalogue()) laws.push_back(name);
  const auto law_name = [&](std::vector<std::string> allowed) -> std::string {
    if (!friction) return "coulomb_viscous";
    const nlohmann::json& first = friction->is_array() && !friction->empty() ? friction->front() : *friction;
    const std::string at = friction->is_array() ? friction_path + "[0]" : friction_path;
    const std::string name = friction_law_name(first, at, allowed);
    if (friction->is_array()) {
      for (std::size_t k = 1; k < friction->size(); ++k) {
        const std::string other =
            friction_law_name((*friction)[k], friction_path + "[" + std::to_string(k) + "]", allowed);
        if (other != name) {
          throw JsonInputError(
              friction_path + "[" + std::to_string(k) + "].law",
              "every joint must have the same law (joint 0 has \"" + name + "\"), got \"" + other + "\"");
        }
      }
    }
    return name;
  };
  const auto finish = [&](auto plant) -> decltype(auto) {
    if (friction) plant = with_joint_frictions(plant, *friction, friction_path);
    r.finish();
    return f(validated_at(plant, path));
  };
  if (type == "signal") {
    if (friction) throw JsonInputError(friction_path, "a signal plant has no friction; remove the key");
    return finish(SignalPlant{.terms = read_disturbance_terms(r.required("terms"), r.child_path("terms"))});
  }
  if (type == "pendulum") {
    law_name({"coulomb_viscous"});  // the paper's pendulum keeps its law
    const Pendulum d = Pendulum::paper();
    return finish(Pendulum{.mass = r.non_negative_number("mass", d.mass),
                           .gravity = r.number("gravity", d.gravity),
                           .length = r.non_negative_number("length", d.length),
                           .inertia = r.positive_number("inertia", d.inertia),
                           .joint_friction = d.joint_friction});
  }
  const std::string law = law_name(laws);
  if (type == "mass_spring") {
    const MassSpring d{};
    const double mass = r.positive_number("mass", d.mass);
    const double stiffness = r.non_negative_number("stiffness", d.stiffness);
    return visit_law_type(law, d.joint_friction, [&](const auto& friction_default) -> decltype(auto) {
      using L = std::decay_t<decltype(friction_default)>;
      return finish(BasicMassSpring<L>{mass, stiffness, friction_default});
    });
  }
  if (type == "stick_slip_rig") {
    const StickSlipRig d{};
    const double mass = r.positive_number("mass", d.mass);
    const double stiffness = r.positive_number("stiffness", d.stiffness);
    const double drive_velocity = r.number("drive_velocity", d.drive_velocity);
    const double drive_start = r.number("drive_start", d.drive_start);
    return visit_law_type(law, d.joint_friction, [&](const auto& friction_default) -> decltype(auto) {
      using L = std::decay_t<decltype(friction_default)>;
      return finish(BasicStickSlipRig<L>{mass, stiffness, drive_velocity, drive_start, friction_default});
    });
  }
  const TwoLinkArm d{};
  const double values[] = {r.positive_number("mass1", d.mass1),
                           r.positive_number("mass2", d.mass2),
                           r.positive_number("length1", d.length1),
                           r.positive_number("length2", d.length2),
                           r.non_negative_number("center1", d.center1),
                           r.non_negative_number("center2", d.center2),
                           r.positive_number("inertia1", d.inertia1),
                           r.positive_number("inertia2", d.inertia2),
                           r.number("gravity", d.gravity)};
  // The arm's own per-joint Coulomb defaults; another law starts from its own defaults.
  return visit_law_type(law, d.joint_friction[0], [&](const auto& friction_default) -> decltype(auto) {
    using L = std::decay_t<decltype(friction_default)>;
    std::array<L, 2> joints{friction_default, friction_default};
    if constexpr (std::is_same_v<L, CoulombViscousFriction>) joints = d.joint_friction;
    return finish(BasicTwoLinkArm<L>{values[0], values[1], values[2], values[3], values[4], values[5], values[6],
                                     values[7], values[8], joints});
  });
}

// --- Controllers -------------------------------------------------------------------------------

/// A number for every joint, or an array of n.
template <int N>
Vec<N> read_per_joint(JsonObjectReader& r, const std::string& key, const Vec<N>& fallback) {
  const nlohmann::json* v = r.optional(key);
  if (!v) return fallback;
  if (v->is_number()) return Vec<N>::Constant(read_number(*v, r.child_path(key)));
  const std::vector<double> values = r.numbers(key, N);
  Vec<N> out;
  for (int j = 0; j < N; ++j) out[j] = values[j];
  return out;
}

/// The controller named by controller_json["type"] for plant (the computed-torque law inverts
/// the estimators' model family of plant, with its nominal parameters).
template <class Plant>
AnyController<ModelPlantOf<Plant>> make_controller(const nlohmann::json& controller_json, const std::string& path,
                                                   const Plant& plant) {
  using ModelPlant = ModelPlantOf<Plant>;
  constexpr int N = Plant::kDim;
  JsonObjectReader r(controller_json, path);
  r.optional("feedback");  // read by the case parser
  std::vector<std::string> names;
  for (const auto& [name, line] : controller_catalogue()) names.push_back(name);
  const std::string type = r.choice("type", names, "");
  const auto done = [&](const auto& c) {
    r.finish();
    return AnyController<ModelPlant>(validated_at(c, path));
  };
  if (type == "twisting") {
    const TwistingController<N> d{};
    return done(TwistingController<N>{.r1 = r.positive_number("r1", d.r1),
                                      .r2 = r.non_negative_number("r2", d.r2),
                                      .amplitude = r.number("amplitude", d.amplitude),
                                      .omega = r.number("omega", d.omega)});
  }
  if (type == "tracking") {
    typename TrackingController<ModelPlant>::Options o;
    o.computed_torque = r.choice("law", {"pd", "computed_torque"}, "computed_torque") == "computed_torque";
    o.kp = read_per_joint<N>(r, "kp", o.kp);
    o.kd = read_per_joint<N>(r, "kd", o.kd);
    o.amplitude = read_per_joint<N>(r, "amplitude", o.amplitude);
    o.omega = r.number("omega", o.omega);
    r.finish();
    validated_at(o, path);
    return AnyController<ModelPlant>(TrackingController<ModelPlant>(coulomb_twin(plant), o));
  }
  if (type == "step") {
    const StepInput<N> d{};
    return done(StepInput<N>{.offset = r.number("offset", d.offset),
                             .amplitude = r.number("amplitude", d.amplitude),
                             .step_time = r.number("step_time", d.step_time)});
  }
  if (type == "chirp") {
    const ChirpInput<N> d{};
    return done(ChirpInput<N>{.amplitude = r.number("amplitude", d.amplitude),
                              .start_frequency = r.non_negative_number("start_frequency", d.start_frequency),
                              .end_frequency = r.non_negative_number("end_frequency", d.end_frequency),
                              .sweep_time = r.positive_number("sweep_time", d.sweep_time)});
  }
  if (type == "multisine") {
    MultisineInput<N> m;
    const auto list = [&](const std::string& key, bool required) -> std::vector<double> {
      const nlohmann::json* v = required ? &r.required(key) : r.optional(key);
      if (!v) return {};
      if (!v->is_array()) throw JsonInputError(r.child_path(key), "expected an array of numbers");
      return r.numbers(key, v->size());
    };
    m.amplitudes = list("amplitudes", true);
    m.frequencies = list("frequencies", true);
    m.phases = list("phases", false);
    return done(m);
  }
  return done(ZeroInput<N>{});
}

}  // namespace stobench
