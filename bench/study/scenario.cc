#include "bench/study/scenario.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <regex>
#include <sstream>

#include "bench/io/json_document.h"
#include "bench/io/json_error_list.h"
#include "bench/io/json_reader.h"
#include "bench/study/case_spec.h"
#include "bench/study/study_limits.h"

namespace stobench {
namespace {

constexpr int kMaxGridPoints = 100000;
constexpr int kMaxSeeds = 1000000;
constexpr std::size_t kMaxSweepIndexDigits = 6;

struct SweepAxis {
  std::string path;
  nlohmann::json::json_pointer pointer;
  std::vector<nlohmann::json> values;  ///< numbers, or strings for a categorical axis
};

/// A list of numbers, or of strings: a categorical axis (a friction law, a discretization, an estimator).
std::vector<nlohmann::json> value_list(const nlohmann::json& spec, const std::string& path) {
  if (!spec.is_array()) {
    throw JsonInputError(path, "expected a list of numbers or of strings, got " + json_snippet(spec));
  }
  if (spec.empty()) throw JsonInputError(path, "empty sweep: give at least one value");
  const bool categorical = spec.front().is_string();
  std::vector<nlohmann::json> values;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    const std::string at = path + "[" + std::to_string(i) + "]";
    if (!categorical) {
      values.emplace_back(read_number(spec[i], at));
    } else if (spec[i].is_string()) {
      values.push_back(spec[i]);
    } else {
      throw JsonInputError(at, "expected a string, as the axis's first value is, got " + json_snippet(spec[i]));
    }
  }
  return values;
}

/// An axis is a list of numbers or strings, or an object of "values" (a list) or "from", "to", "count"
/// and "spacing", with an optional "label" and "unit" that name the axis in figures and tables.
std::vector<nlohmann::json> read_axis_values(const nlohmann::json& spec, const std::string& path) {
  if (spec.is_array()) return value_list(spec, path);
  JsonObjectReader r(spec, path);
  r.string("label", "");
  r.string("unit", "");
  if (const nlohmann::json* values = r.optional("values")) {
    if (r.has("from") || r.has("to") || r.has("count") || r.has("spacing"))
      throw JsonInputError(r.child_path("values"), "give either \"values\" or \"from\", \"to\" and \"count\"");
    r.finish();
    return value_list(*values, r.child_path("values"));
  }
  const double from = r.number("from"), to = r.number("to");
  const long count = r.integer("count", 0, 1, kMaxGridPoints);
  if (count == 0) throw JsonInputError(r.child_path("count"), "missing; give the number of values (>= 1)");
  const std::string spacing = r.choice("spacing", {"linear", "log"}, "linear");
  r.finish();
  if (spacing == "log" && !(from > 0 && to > 0)) {
    throw JsonInputError(path, "a log spacing needs from > 0 and to > 0");
  }
  std::vector<nlohmann::json> values;
  for (long i = 0; i < count; ++i) {
    const double s = count == 1 ? 0.0 : static_cast<double>(i) / static_cast<double>(count - 1);
    // The end points are exact, so a swept value reads as written.
    values.push_back(i == 0             ? from
                     : i == count - 1   ? to
                     : spacing == "log" ? from * std::pow(to / from, s)
                                        : from + s * (to - from));
  }
  return values;
}

/// The paths of every leaf of the type of `like` (number or string), for "did you mean" on a misspelt
/// sweep path.
void leaf_paths(const nlohmann::json& j, const nlohmann::json& like, const std::string& prefix,
                std::vector<std::string>& out) {
  if (j.is_number() == like.is_number() && j.is_string() == like.is_string() && !j.is_structured()) {
    out.push_back(prefix);
  }
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) leaf_paths(v, like, prefix.empty() ? k : prefix + "." + k, out);
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) leaf_paths(j[i], like, prefix + "[" + std::to_string(i) + "]", out);
  }
}

/// A name that is one path component of the output tree, never "." or "..".
bool is_single_path_component(const std::string& name) {
  const bool allowed = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
  return allowed && name != "." && name != "..";
}

}  // namespace

std::string scenario_fingerprint(const nlohmann::json& source) {
  std::uint64_t hash = 0xcbf29ce484222325ull;  // FNV-1a 64: offset basis and prime
  for (const char c : source.dump()) hash = (hash ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

nlohmann::json::json_pointer sweep_path_pointer(const std::string& path, const std::string& where) {
  const auto bad = [&] {
    return JsonInputError(
        where, "ill-formed sweep path \"" + path + "\"; write it like sampling.delta or estimators[0].params.alpha");
  };
  std::string pointer;
  std::stringstream segments(path);
  std::string segment;
  while (std::getline(segments, segment, '.')) {
    const std::size_t bracket = segment.find('[');
    const std::string name = segment.substr(0, bracket);
    if (name.empty() || name.find_first_of("]/~") != std::string::npos) throw bad();
    pointer += "/" + name;
    for (std::size_t i = bracket; i != std::string::npos && i < segment.size();) {
      const std::size_t close = segment.find(']', i);
      if (segment[i] != '[' || close == std::string::npos || close == i + 1) throw bad();
      const std::string index = segment.substr(i + 1, close - i - 1);
      if (index.find_first_not_of("0123456789") != std::string::npos) throw bad();
      // Longer indices would overflow the JSON pointer's index; no scenario's array is that long.
      if (index.size() > kMaxSweepIndexDigits) {
        throw JsonInputError(where, "the index [" + index + "] in sweep path \"" + path +
                                        "\" is out of range (at most " + std::to_string(kMaxSweepIndexDigits) +
                                        " digits)");
      }
      pointer += "/" + index;
      i = close + 1;
    }
  }
  if (pointer.empty() || path.back() == '.') throw bad();
  return nlohmann::json::json_pointer(pointer);
}

std::uint64_t replicate_seed(std::uint64_t base, int replicate) {
  // SplitMix64 (Steele, Lea, Flood 2014): a portable, well-mixed function of base + r.
  std::uint64_t z = base + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(replicate) + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

bool TraceSelection::contains(CellId c) const { return std::find(cells.begin(), cells.end(), c) != cells.end(); }

CellId parse_cell_id(const std::string& text, const Scenario& s, const std::string& where) {
  static const std::regex kCellName("g([0-9]{1,9})_r([0-9]{1,9})");
  std::smatch m;
  if (!std::regex_match(text, m, kCellName)) {
    throw JsonInputError(where, "\"" + text +
                                    "\" is not a cell; name it g<G>_r<R> (grid point G, replicate R, from 0), " +
                                    "as its file in cells/ is named, e.g. g0_r0");
  }
  const CellId c{std::stoi(m[1]), std::stoi(m[2])};
  if (c.grid >= static_cast<int>(s.grid.size()) || c.replicate >= s.seed_count) {
    throw JsonInputError(where, "cell " + text + " is not in study \"" + s.name + "\": it has grid points 0.." +
                                    std::to_string(s.grid.size() - 1) + " and replicates 0.." +
                                    std::to_string(s.seed_count - 1));
  }
  // The labels name the trace's columns (LABEL:q_hat), so they must stand in a CSV header.
  for (const std::string& label : s.estimator_labels) {
    if (label.find_first_of(",\"\r\n") != std::string::npos) {
      throw JsonInputError(where, "estimator label " + nlohmann::json(label).dump() +
                                      " cannot name a trace column (no ',', '\"' or line break); rename it to trace "
                                      "a cell");
    }
  }
  return c;
}

TraceSelection read_trace_selection(const nlohmann::json& section, const Scenario& s, const std::string& path) {
  JsonObjectReader r(section, path);
  TraceSelection traces;
  const nlohmann::json& cells = r.required("cells");
  const std::string cells_path = r.child_path("cells");
  if (!cells.is_array()) throw JsonInputError(cells_path, "expected a list of cells such as [\"g0_r0\"]");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string where = cells_path + "[" + std::to_string(i) + "]";
    if (!cells[i].is_string())
      throw JsonInputError(where, "expected a cell name such as \"g0_r0\", got " + json_snippet(cells[i]));
    const CellId c = parse_cell_id(cells[i].get<std::string>(), s, where);
    if (traces.contains(c)) throw JsonInputError(where, "cell " + cells[i].get<std::string>() + " is named twice");
    traces.cells.push_back(c);
  }
  traces.stride = static_cast<int>(r.integer("stride", 1, 1, 1 << 30));
  r.finish();
  return traces;
}

namespace {

/// The axes of "sweep", each checked against base (the scenario without its sweep).
std::vector<SweepAxis> read_sweep_axes(const nlohmann::json& sweep, const std::string& sweep_path,
                                       const nlohmann::json& base) {
  if (!sweep.is_object()) throw JsonInputError(sweep_path, "expected an object of {\"path\": [values...]}");
  if (sweep.empty()) throw JsonInputError(sweep_path, "empty sweep: remove it, or name at least one parameter");
  std::vector<SweepAxis> axes;
  std::size_t total = 1;
  for (const auto& [path, values] : sweep.items()) {
    const std::string where = sweep_path + "[\"" + path + "\"]";
    SweepAxis axis{path, sweep_path_pointer(path, where), read_axis_values(values, where)};
    // A swept field must be in the scenario with a value of the axis's type (its value when not
    // swept), so a misspelt path is caught here rather than silently adding a key.
    const nlohmann::json& like = axis.values.front();
    if (!base.contains(axis.pointer) || base.at(axis.pointer).is_number() != like.is_number() ||
        base.at(axis.pointer).is_string() != like.is_string()) {
      std::string message = std::string("no ") + (like.is_string() ? "string" : "numeric") + " field \"" + path +
                            "\" in the scenario (give it a value there to sweep it)";
      std::vector<std::string> known;
      leaf_paths(base, like, "", known);
      if (auto near = closest_match(path, known)) message += " (did you mean \"" + *near + "\"?)";
      throw JsonInputError(where, message);
    }
    total *= axis.values.size();
    if (total > kMaxGridPoints) throw JsonInputError(sweep_path, "the grid has more than 100000 points");
    axes.push_back(std::move(axis));
  }
  return axes;
}

/// parse_scenario, each section read through errors (json_error_list.h).
Scenario read_scenario(const nlohmann::json& document, const std::string& source_name, JsonErrorList& errors) {
  const std::string root = source_name + ": $";
  JsonObjectReader top(document, root);
  errors.check("schema", [&] {
    const std::string schema = top.string("schema");
    if (schema != kScenarioSchema) {
      throw JsonInputError(top.child_path("schema"),
                           "expected \"" + std::string(kScenarioSchema) + "\", got \"" + schema + "\"");
    }
  });
  Scenario s;
  s.source = document;
  s.source.erase("fingerprint");
  s.source.erase("traces");  // what the study writes, not what it computes (TraceSelection)
  s.fingerprint = scenario_fingerprint(s.source);
  if (const nlohmann::json* recorded = top.optional("fingerprint"); recorded && *recorded != s.fingerprint) {
    errors.check("fingerprint", [&] {
      throw JsonInputError(top.child_path("fingerprint"),
                           json_snippet(*recorded) + " is not this scenario's fingerprint \"" + s.fingerprint +
                               "\": the file was edited after stobench wrote it; remove the key to run it as a new "
                               "scenario");
    });
  }
  errors.check("name", [&] {
    s.name = top.string("name");
    if (!is_single_path_component(s.name)) {
      throw JsonInputError(top.child_path("name"),
                           "expected a name of letters, digits, '_', '-' and '.', other than \".\" and \"..\" (it "
                           "names the study's directory under --out), got " +
                               json_snippet(top.required("name")));
    }
  });
  if (const nlohmann::json* seeds = top.optional("seeds")) {
    errors.check("seeds", [&] {
      JsonObjectReader r(*seeds, top.child_path("seeds"));
      const nlohmann::json& base = r.required("base");
      if (!base.is_number_unsigned() && !(base.is_number_integer() && base.get<std::int64_t>() >= 0)) {
        throw JsonInputError(r.child_path("base"),
                             "expected a whole number >= 0 (a 64-bit seed), got " + json_snippet(base));
      }
      s.base_seed = base.get<std::uint64_t>();
      s.seed_count = static_cast<int>(r.integer("count", 1, 1, kMaxSeeds));
      r.finish();
    });
  }

  if (const nlohmann::json* units = top.optional("units")) {
    errors.check("units", [&] {
      JsonObjectReader r(*units, top.child_path("units"));
      r.string("position");
      r.finish();
    });
  }

  std::vector<SweepAxis> axes;
  nlohmann::json base = s.source;
  base.erase("sweep");
  if (const nlohmann::json* sweep = top.optional("sweep")) {
    // A sweep with an error leaves the grid to the scenario itself, whose sections are then checked.
    errors.check("sweep", [&] { axes = read_sweep_axes(*sweep, top.child_path("sweep"), base); });
  }
  // The grid, last axis fastest.
  std::size_t total = 1;
  for (const SweepAxis& a : axes) total *= a.values.size();
  errors.check("seeds", [&] { check_cell_count(static_cast<long>(total), s.seed_count, root); });
  for (std::size_t g = 0; g < total; ++g) {
    GridPoint point{{}, base};
    std::size_t rest = g;
    std::vector<std::pair<std::string, nlohmann::json>> reversed;
    for (std::size_t a = axes.size(); a-- > 0;) {
      nlohmann::json v = axes[a].values[rest % axes[a].values.size()];
      rest /= axes[a].values.size();
      // An integer field stays an integer where the value is whole (a count swept as 1, 2, 4).
      if (v.is_number() && base.at(axes[a].pointer).is_number_integer()) {
        const double x = v.get<double>();
        if (std::floor(x) == x && std::abs(x) < 9.007199254740992e15) v = static_cast<std::int64_t>(x);
      }
      point.scenario[axes[a].pointer] = v;
      reversed.emplace_back(axes[a].path, v);
    }
    point.overrides.assign(reversed.rbegin(), reversed.rend());
    std::string where = root;
    if (!axes.empty()) where = source_name + " (grid point " + std::to_string(g) + "): $";
    // Unknown keys at every level are rejected by parse_case, which reads the whole scenario.
    const CaseSpec c = parse_case(point.scenario, where, errors);
    check_case(c, errors);
    errors.check("sampling", [&] { check_cell_cost(c, where); });
    std::vector<std::string> labels;
    for (const EstimatorSpec& e : c.estimators) labels.push_back(e.label);
    if (g == 0) s.estimator_labels = labels;
    // (When every error is listed, an estimator with an error is missing from the labels of its grid points.)
    if (labels.size() == s.estimator_labels.size() && labels != s.estimator_labels) {
      // A swept estimator name without a label would name the rows of every grid point by the first.
      errors.check("estimators", [&] {
        throw JsonInputError(where + ".estimators",
                             "the estimators' labels change across the grid; give a swept "
                             "estimator a \"label\" of its own");
      });
    }
    s.grid.push_back(std::move(point));
  }
  if (const nlohmann::json* traces = top.optional("traces")) {
    errors.check("traces", {"seeds", "sweep"},
                 [&] { s.traces = read_trace_selection(*traces, s, top.child_path("traces")); });
  }
  return s;
}

}  // namespace

Scenario parse_scenario(const nlohmann::json& document, const std::string& source_name) {
  JsonErrorList errors(JsonErrorList::Mode::kStopAtFirst);
  return read_scenario(document, source_name, errors);
}

std::vector<std::string> scenario_errors(const nlohmann::json& document, const std::string& source_name) {
  JsonErrorList errors(JsonErrorList::Mode::kListAll);
  try {
    read_scenario(document, source_name, errors);
  } catch (const std::invalid_argument& e) {
    // An error outside every section (the document is not an object): nothing further can be read.
    std::vector<std::string> messages = errors.messages();
    messages.emplace_back(e.what());
    return messages;
  }
  return errors.messages();
}

Scenario load_scenario(const std::string& path) { return parse_scenario(read_json_file(path), path); }

}  // namespace stobench
