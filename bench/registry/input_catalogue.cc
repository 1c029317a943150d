#include "bench/registry/input_catalogue.h"

#include "bench/io/json_reader.h"

namespace stobench {

const std::vector<InputKind>& noise_kinds() {
  static const std::vector<InputKind> kinds = {
      {"none", {}, "no noise"},
      {"gaussian", {"std"}, "white Gaussian noise of standard deviation std"},
      {"uniform", {"bound"}, "white noise uniform on [-bound, bound]"},
      {"sinusoidal",
       {"amplitude", "frequency", "phase_step"},
       "amplitude sin(frequency t + j phase_step) on coordinate j [rad/s]"},
  };
  return kinds;
}

const std::vector<InputKind>& sensor_imperfections() {
  static const std::vector<InputKind> kinds = {
      {"noise", {"kind"}, "added to q: one of the noise kinds"},
      {"quantization",
       {"counts_per_revolution", "resolution"},
       "an encoder: exactly one of counts per revolution and resolution [position per count]"},
      {"delay_samples", {}, "an integer d >= 0: the loop receives y(k - d)"},
      {"jitter", {}, "J in [0, 0.5): sampled at k delta + U[-J delta, J delta], told k delta"},
      {"faults",
       {"probability", "kind", "spike_magnitude"},
       "each sample corrupted with a probability: nan, inf or spike (q +- spike_magnitude)"},
  };
  return kinds;
}

const std::vector<InputKind>& disturbance_term_kinds() {
  static const std::vector<InputKind> kinds = {
      {"constant", {"value"}, "c"},
      {"sinusoid", {"amplitude", "frequency", "phase"}, "a sin(w t + phi), w in rad/s, phase 0 by default"},
      {"step", {"height", "time"}, "h for t >= t0, else 0"},
      {"ramp", {"slope", "time"}, "s (t - t0) for t >= t0, else 0; t0 = 0 by default"},
  };
  return kinds;
}

namespace {

/// One term: {"kind": "constant" | "sinusoid" | "step" | "ramp", its keys}.
DisturbanceTerm read_disturbance_term(const nlohmann::json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  const std::string kind = r.choice("kind", kind_names(disturbance_term_kinds()), "");
  DisturbanceTerm term;
  if (kind == "constant") term = DisturbanceTerm::constant(r.number("value"));
  if (kind == "sinusoid") {
    term = DisturbanceTerm::sinusoid(r.number("amplitude"), r.number("frequency"), r.number("phase", 0.0));
  }
  if (kind == "step") term = DisturbanceTerm::step(r.number("height"), r.number("time"));
  if (kind == "ramp") term = DisturbanceTerm::ramp(r.number("slope"), r.number("time", 0.0));
  r.finish();
  return term;
}

}  // namespace

std::vector<DisturbanceTerm> read_disturbance_terms(const nlohmann::json& terms, const std::string& path) {
  if (!terms.is_array()) {
    throw JsonInputError(path,
                         "expected an array of terms, e.g. [{\"kind\": \"sinusoid\", \"amplitude\": 0.5, "
                         "\"frequency\": 2}], got " +
                             json_snippet(terms));
  }
  std::vector<DisturbanceTerm> out;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    out.push_back(read_disturbance_term(terms[i], path + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<std::string> kind_names(const std::vector<InputKind>& kinds) {
  std::vector<std::string> names;
  for (const InputKind& k : kinds) names.push_back(k.name);
  return names;
}

std::vector<std::pair<std::string, std::string>> input_catalogue(const std::vector<InputKind>& kinds) {
  std::vector<std::pair<std::string, std::string>> entries;
  for (const InputKind& k : kinds) {
    std::string keys;
    for (const std::string& key : k.keys) keys.append(keys.empty() ? "" : ", ").append(key);
    entries.emplace_back(k.name, (keys.empty() ? "" : "keys: " + keys + "; ") + k.meaning);
  }
  return entries;
}

}  // namespace stobench
