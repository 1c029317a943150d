#include "bench/study/cell_files.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "bench/io/json_document.h"
#include "bench/io/json_reader.h"

namespace stobench {
namespace fs = std::filesystem;
namespace {

std::string cell_name(int grid, int replicate, const char* extension = ".json") {
  char name[64];
  std::snprintf(name, sizeof name, "g%d_r%d%s", grid, replicate, extension);
  return name;
}

/// What two copies of a cell must agree on: everything but the measured step costs.
nlohmann::json reproducible_part(const CellResult& cell) {
  nlohmann::json j = to_json(cell);
  for (nlohmann::json& e : j.at("estimators")) e.erase("ns_per_step");
  return j;
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

double number_or_nan(const nlohmann::json& v, const std::string& path) {
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : read_number(v, path);
}

/// A time or an error magnitude: a number >= 0, or null (NaN) where the metric has no value.
double magnitude_or_nan(JsonObjectReader& r, const std::string& key) {
  const double x = number_or_nan(r.required(key), r.child_path(key));
  if (x < 0) throw JsonInputError(r.child_path(key), "expected a number >= 0 or null, got " + std::to_string(x));
  return x;
}

ErrorMetrics metrics_from_json(const nlohmann::json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  ErrorMetrics m;
  m.band = r.positive_number("band");
  m.min_dwell = r.non_negative_number("min_dwell", 0.0);
  const double t = magnitude_or_nan(r, "convergence_time");
  if (!std::isnan(t)) m.convergence_time = t;
  r.boolean("converged", false);
  m.peak = magnitude_or_nan(r, "peak");
  m.max_after_convergence = magnitude_or_nan(r, "max_after_convergence");
  m.rms_after_convergence = magnitude_or_nan(r, "rms_after_convergence");
  r.finish();
  return m;
}

}  // namespace

nlohmann::json to_json(const CellResult& cell) {
  nlohmann::json estimators = nlohmann::json::array();
  for (const EstimatorOutcome& e : cell.estimators) {
    nlohmann::json o = {{"label", e.label},
                        {"params", e.params},
                        {"position", to_json(e.position)},
                        {"velocity", to_json(e.velocity)},
                        {"chattering", number_or_null(e.chattering)},
                        {"steps", e.steps},
                        {"rejected_measurements", e.rejected_measurements},
                        {"diverged", e.diverged},
                        {"ns_per_step", e.ns_per_step}};
    // Only in the cells of a case that asks for them, so the other cells stay as they were.
    if (e.max_position_error_in_window)
      o["max_position_error_in_window"] = number_or_null(*e.max_position_error_in_window);
    if (e.max_velocity_error_in_window)
      o["max_velocity_error_in_window"] = number_or_null(*e.max_velocity_error_in_window);
    if (e.implicit_fallbacks > 0) o["implicit_fallbacks"] = e.implicit_fallbacks;
    for (auto [key, field] : {std::pair{"position_in_window", &e.position_in_window},
                              std::pair{"velocity_in_window", &e.velocity_in_window}}) {
      if (*field) o[key] = {{"rms", number_or_null((*field)->rms)}, {"max", number_or_null((*field)->max)}};
    }
    estimators.push_back(std::move(o));
  }
  return {{"grid_index", cell.grid_index},
          {"replicate", cell.replicate},
          {"seed", cell.seed},
          {"fingerprint", cell.fingerprint},
          {"estimators", estimators}};
}

CellResult cell_from_json(const nlohmann::json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  CellResult cell;
  cell.grid_index = static_cast<int>(r.integer("grid_index", -1, 0, 1 << 30));
  cell.replicate = static_cast<int>(r.integer("replicate", -1, 0, 1 << 30));
  const nlohmann::json& seed = r.required("seed");
  if (!seed.is_number_unsigned()) throw JsonInputError(r.child_path("seed"), "expected an unsigned 64-bit integer");
  cell.seed = seed.get<std::uint64_t>();
  cell.fingerprint = r.string("fingerprint");
  const nlohmann::json& list = r.required("estimators");
  if (!list.is_array()) throw JsonInputError(r.child_path("estimators"), "expected an array");
  for (std::size_t i = 0; i < list.size(); ++i) {
    JsonObjectReader e(list[i], r.child_path("estimators") + "[" + std::to_string(i) + "]");
    EstimatorOutcome o;
    o.label = e.string("label");
    if (const nlohmann::json* p = e.optional("params")) {
      if (!p->is_object() && !p->is_null()) {
        throw JsonInputError(e.child_path("params"),
                             "expected the estimator's parameters as an object, got " + json_snippet(*p));
      }
      o.params = *p;
    }
    o.position = metrics_from_json(e.required("position"), e.child_path("position"));
    o.velocity = metrics_from_json(e.required("velocity"), e.child_path("velocity"));
    o.chattering = magnitude_or_nan(e, "chattering");
    for (auto [key, field] : {std::pair{"max_position_error_in_window", &o.max_position_error_in_window},
                              std::pair{"max_velocity_error_in_window", &o.max_velocity_error_in_window}}) {
      if (const nlohmann::json* v = e.optional(key)) *field = number_or_nan(*v, e.child_path(key));
    }
    for (auto [key, field] : {std::pair{"position_in_window", &o.position_in_window},
                              std::pair{"velocity_in_window", &o.velocity_in_window}}) {
      if (const nlohmann::json* v = e.optional(key)) {
        JsonObjectReader w(*v, e.child_path(key));
        *field = WindowErrors{magnitude_or_nan(w, "rms"), magnitude_or_nan(w, "max")};
        w.finish();
      }
    }
    o.steps = e.integer("steps", 0, 0, 1L << 40);
    o.rejected_measurements = e.integer("rejected_measurements", 0, 0, o.steps);
    o.implicit_fallbacks = e.integer("implicit_fallbacks", 0, 0, o.steps);
    o.diverged = e.boolean("diverged", false);
    o.ns_per_step = e.non_negative_number("ns_per_step", 0.0);
    e.finish();
    cell.estimators.push_back(o);
  }
  r.finish();
  return cell;
}

std::string cell_file(const std::string& study_dir, int grid, int replicate) {
  return (fs::path(study_dir) / "cells" / cell_name(grid, replicate)).string();
}

std::string trace_file(const std::string& study_dir, int grid, int replicate) {
  return (fs::path(study_dir) / "traces" / cell_name(grid, replicate, ".csv")).string();
}

CellResult parse_cell(const nlohmann::json& document, const Scenario& s, const std::string& path) {
  const std::string root = path + ": $";
  CellResult cell = cell_from_json(document, root);
  const std::string remedy = "; remove the file and rerun the study to recompute it";
  if (cell.fingerprint != s.fingerprint) {
    throw JsonInputError(root + ".fingerprint", "\"" + cell.fingerprint + "\", but study \"" + s.name +
                                                    "\" has scenario fingerprint \"" + s.fingerprint +
                                                    "\": the cell ran another version of the scenario" + remedy);
  }
  if (cell.grid_index >= static_cast<int>(s.grid.size())) {
    throw JsonInputError(root + ".grid_index", "grid point " + std::to_string(cell.grid_index) + ", but study \"" +
                                                   s.name + "\" has " + std::to_string(s.grid.size()) +
                                                   " grid point(s)" + remedy);
  }
  if (cell.replicate >= s.seed_count) {
    throw JsonInputError(root + ".replicate", "replicate " + std::to_string(cell.replicate) + ", but study \"" +
                                                  s.name + "\" has " + std::to_string(s.seed_count) + " seed(s)" +
                                                  remedy);
  }
  const std::string expected_name = cell_name(cell.grid_index, cell.replicate);
  if (fs::path(path).filename() != expected_name) {
    throw std::invalid_argument(path + ": holds cell (grid point " + std::to_string(cell.grid_index) + ", replicate " +
                                std::to_string(cell.replicate) + "), whose file is " + expected_name +
                                "; a stray copy? remove it");
  }
  const std::uint64_t seed = replicate_seed(s.base_seed, cell.replicate);
  if (cell.seed != seed) {
    throw JsonInputError(root + ".seed", "seed " + std::to_string(cell.seed) + ", but replicate " +
                                             std::to_string(cell.replicate) + " of study \"" + s.name + "\" has seed " +
                                             std::to_string(seed) + remedy);
  }
  if (cell.estimators.size() != s.estimator_labels.size()) {
    throw JsonInputError(root + ".estimators", std::to_string(cell.estimators.size()) + " estimator(s), but study \"" +
                                                   s.name + "\" runs " + std::to_string(s.estimator_labels.size()) +
                                                   remedy);
  }
  for (std::size_t e = 0; e < cell.estimators.size(); ++e) {
    if (cell.estimators[e].label != s.estimator_labels[e]) {
      throw JsonInputError(root + ".estimators[" + std::to_string(e) + "].label",
                           "\"" + cell.estimators[e].label + "\", but estimator " + std::to_string(e) + " of study \"" +
                               s.name + "\" is \"" + s.estimator_labels[e] + "\"" + remedy);
    }
  }
  return cell;
}

std::vector<CellOnDisk> read_cells(const std::string& study_dir, const Scenario& s) {
  std::vector<CellOnDisk> cells;
  const fs::path dir = fs::path(study_dir) / "cells";
  if (!fs::exists(dir)) return cells;
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".json") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) cells.push_back({f, parse_cell(read_json_file(f), s, f)});
  return cells;
}

std::vector<CellResult> join_cells(std::vector<CellOnDisk> cells) {
  std::stable_sort(cells.begin(), cells.end(), [](const CellOnDisk& a, const CellOnDisk& b) {
    return std::tie(a.cell.grid_index, a.cell.replicate) < std::tie(b.cell.grid_index, b.cell.replicate);
  });
  std::vector<CellResult> joined;
  const CellOnDisk* previous = nullptr;
  for (const CellOnDisk& c : cells) {
    if (previous && previous->cell.grid_index == c.cell.grid_index && previous->cell.replicate == c.cell.replicate) {
      if (reproducible_part(previous->cell) != reproducible_part(c.cell)) {
        throw std::invalid_argument(previous->path + " and " + c.path +
                                    " are two different results of one cell; keep the right one, delete the other "
                                    "(or both, to recompute it), then merge again");
      }
      continue;
    }
    joined.push_back(c.cell);
    previous = &c;
  }
  return joined;
}

}  // namespace stobench
