#include "bench/study/result_table.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "bench/io/json_document.h"
#include "bench/io/json_reader.h"
#include "bench/io/provenance.h"
#include "bench/metrics/statistics.h"
#include "bench/study/table_columns.h"

namespace stobench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const CellResult& cell_at(const std::vector<const CellResult*>& index, const Scenario& s, int g, int r) {
  const CellResult* c = index[static_cast<std::size_t>(g) * s.seed_count + r];
  if (!c)
    throw std::invalid_argument("the study is incomplete: cell (grid point " + std::to_string(g) + ", replicate " +
                                std::to_string(r) + ") is missing; run the missing shards, then merge again");
  return *c;
}

std::vector<const CellResult*> index_cells(const Scenario& s, const std::vector<CellResult>& cells) {
  std::vector<const CellResult*> index(s.grid.size() * s.seed_count, nullptr);
  for (const CellResult& c : cells) {
    if (c.grid_index < 0 || c.grid_index >= static_cast<int>(s.grid.size()) || c.replicate < 0 ||
        c.replicate >= s.seed_count) {
      throw std::invalid_argument("a cell (grid point " + std::to_string(c.grid_index) + ", replicate " +
                                  std::to_string(c.replicate) + ") does not belong to study " + s.name);
    }
    index[static_cast<std::size_t>(c.grid_index) * s.seed_count + c.replicate] = &c;
  }
  return index;
}

/// Whether a summary also lists its per-seed values ("values": one per replicate, in replicate order, null where
/// the metric has none), for the figures over seeds (box plots): the main metrics only.
enum class PerSeed { kOmitted, kListed };

template <class Get>
nlohmann::json summary_over(const Scenario& s, const std::vector<const CellResult*>& index, int g, std::size_t e,
                            Get get, PerSeed per_seed = PerSeed::kOmitted) {
  std::vector<double> values;
  for (int r = 0; r < s.seed_count; ++r) values.push_back(get(cell_at(index, s, g, r).estimators.at(e)));
  nlohmann::json summary = to_json(summarize_values(values));
  if (per_seed == PerSeed::kListed) {
    nlohmann::json& listed = summary["values"] = nlohmann::json::array();
    for (double v : values) listed.push_back(std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr));
  }
  return summary;
}

nlohmann::json metric_summaries(const Scenario& s, const std::vector<const CellResult*>& index, int g, std::size_t e,
                                ErrorMetrics EstimatorOutcome::*which,
                                std::optional<WindowErrors> EstimatorOutcome::*in_window) {
  const auto field = [&](auto get, PerSeed per_seed = PerSeed::kOmitted) {
    return summary_over(
        s, index, g, e, [&](const EstimatorOutcome& o) { return get(o.*which); }, per_seed);
  };
  nlohmann::json j = {
      {"convergence_time", field(
                               [](const ErrorMetrics& m) {
                                 return m.convergence_time ? *m.convergence_time
                                                           : std::numeric_limits<double>::quiet_NaN();
                               },
                               PerSeed::kListed)},
      {"peak", field([](const ErrorMetrics& m) { return m.peak; })},
      {"rms_after_convergence", field([](const ErrorMetrics& m) { return m.rms_after_convergence; }, PerSeed::kListed)},
      {"max_after_convergence", field([](const ErrorMetrics& m) { return m.max_after_convergence; })}};
  // Only in the rows of a study with a metrics.window, so the other tables stay as they were.
  if (cell_at(index, s, g, 0).estimators.at(e).*in_window) {
    const auto window_field = [&](double WindowErrors::*get) {
      return summary_over(s, index, g, e, [&](const EstimatorOutcome& o) {
        return (o.*in_window).value_or(WindowErrors{kNaN, kNaN}).*get;
      });
    };
    j["rms_in_window"] = window_field(&WindowErrors::rms);
    j["max_in_window"] = window_field(&WindowErrors::max);
  }
  return j;
}

nlohmann::json grid_parameters(const GridPoint& p) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [path, value] : p.overrides) j[path] = value;
  return j;
}

}  // namespace

nlohmann::json table_rows(const Scenario& s, const std::vector<CellResult>& cells) {
  const std::vector<const CellResult*> index = index_cells(s, cells);
  nlohmann::json rows = nlohmann::json::array();
  bool any_fallback = false;
  for (int g = 0; g < static_cast<int>(s.grid.size()); ++g) {
    for (std::size_t e = 0; e < s.estimator_labels.size(); ++e) {
      int converged = 0, diverged = 0;
      long implicit_fallbacks = 0;
      for (int r = 0; r < s.seed_count; ++r) {
        const EstimatorOutcome& o = cell_at(index, s, g, r).estimators.at(e);
        converged += o.velocity.convergence_time.has_value();
        diverged += o.diverged;
        implicit_fallbacks += o.implicit_fallbacks;
      }
      // The metric summaries are over the runs that did not diverge (their metrics are NaN).
      rows.push_back(
          {{"grid_index", g},
           {"parameters", grid_parameters(s.grid[g])},
           {"estimator", s.estimator_labels[e]},
           {"estimator_params", cell_at(index, s, g, 0).estimators.at(e).params},
           {"runs", s.seed_count},
           {"converged_fraction", static_cast<double>(converged) / s.seed_count},
           {"velocity_band", cell_at(index, s, g, 0).estimators.at(e).velocity.band},
           {"diverged_runs", diverged},
           {"rejected_measurements",
            summary_over(s, index, g, e,
                         [](const EstimatorOutcome& o) { return static_cast<double>(o.rejected_measurements); })},
           {"velocity",
            metric_summaries(s, index, g, e, &EstimatorOutcome::velocity, &EstimatorOutcome::velocity_in_window)},
           {"position",
            metric_summaries(s, index, g, e, &EstimatorOutcome::position, &EstimatorOutcome::position_in_window)},
           {"chattering", summary_over(s, index, g, e, [](const EstimatorOutcome& o) { return o.chattering; })}});
      any_fallback = any_fallback || implicit_fallbacks > 0;
    }
  }
  // Only in the tables of a study where an implicit scheme fell back, so the others stay as they were.
  if (any_fallback) {
    std::size_t i = 0;
    for (int g = 0; g < static_cast<int>(s.grid.size()); ++g) {
      for (std::size_t e = 0; e < s.estimator_labels.size(); ++e) {
        rows[i++]["implicit_fallbacks"] = summary_over(
            s, index, g, e, [](const EstimatorOutcome& o) { return static_cast<double>(o.implicit_fallbacks); });
      }
    }
  }
  return rows;
}

nlohmann::json table_timings(const Scenario& s, const std::vector<CellResult>& cells) {
  const std::vector<const CellResult*> index = index_cells(s, cells);
  nlohmann::json timings = nlohmann::json::array();
  for (int g = 0; g < static_cast<int>(s.grid.size()); ++g) {
    for (std::size_t e = 0; e < s.estimator_labels.size(); ++e) {
      timings.push_back(
          {{"grid_index", g},
           {"estimator", s.estimator_labels[e]},
           {"ns_per_step", summary_over(s, index, g, e, [](const EstimatorOutcome& o) { return o.ns_per_step; })}});
    }
  }
  return timings;
}

nlohmann::json build_table(const Scenario& s, const std::vector<CellResult>& cells, const nlohmann::json& run_info) {
  nlohmann::json provenance = provenance_json();
  provenance["run"] = run_info;
  provenance["library_versions"] = {
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                    std::to_string(EIGEN_MINOR_VERSION)},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)}};
  return {{"schema", kTableSchema},
          {"study", s.name},
          {"provenance", provenance},
          {"scenario", s.source},
          {"scenario_fingerprint", s.fingerprint},
          {"seeds",
           {{"base", s.base_seed},
            {"count", s.seed_count},
            {"rule", "replicate r uses SplitMix64(base + r), the same for every grid point"}}},
          {"grid_size", s.grid.size()},
          {"rows", table_rows(s, cells)},
          {"timings", table_timings(s, cells)}};
}

namespace {

void check_summary(const nlohmann::json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  for (const char* field : {"mean", "std", "median", "q05", "q95"}) {
    const nlohmann::json& v = r.required(field);
    if (!v.is_null()) read_number(v, r.child_path(field));
  }
  const long count = r.integer("count", 0, 0, 1L << 40);
  // The per-seed values of the main metrics (tables written before they were listed have none).
  if (const nlohmann::json* values = r.optional("values")) {
    const std::string values_path = r.child_path("values");
    if (!values->is_array()) throw JsonInputError(values_path, "expected the per-seed values as an array");
    long finite = 0;
    for (std::size_t i = 0; i < values->size(); ++i) {
      if ((*values)[i].is_null()) continue;
      read_number((*values)[i], values_path + "[" + std::to_string(i) + "]");
      ++finite;
    }
    if (finite != count) {
      throw JsonInputError(values_path, std::to_string(finite) +
                                            " value(s) that are not null, but the summary counts " +
                                            std::to_string(count) + "; the table was edited: regenerate it");
    }
  }
  r.finish();
}

void check_error_summaries(const nlohmann::json& j, const std::string& path) {
  JsonObjectReader r(j, path);
  for (const char* metric : {"convergence_time", "peak", "rms_after_convergence", "max_after_convergence"}) {
    check_summary(r.required(metric), r.child_path(metric));
  }
  for (const char* metric : {"rms_in_window", "max_in_window"}) {
    if (const nlohmann::json* v = r.optional(metric)) check_summary(*v, r.child_path(metric));
  }
  r.finish();
}

nlohmann::json check_table(nlohmann::json table, const std::string& source_name) {
  JsonObjectReader r(table, source_name + ": $");
  const std::string schema = r.string("schema");
  if (schema != kTableSchema) {
    throw JsonInputError(r.child_path("schema"),
                         "expected \"" + std::string(kTableSchema) + "\", got \"" + schema + "\"");
  }
  r.string("study");
  // Every field the Markdown shows is required here, so table_markdown never meets a missing one.
  JsonObjectReader seeds = r.object("seeds");
  seeds.integer("count", 1, 1L << 40);
  const nlohmann::json& rows = r.required("rows");
  if (!rows.is_array()) throw JsonInputError(r.child_path("rows"), "expected an array of rows");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    JsonObjectReader row(rows[i], r.child_path("rows") + "[" + std::to_string(i) + "]");
    row.integer("grid_index", 0, 1L << 30);
    const nlohmann::json& parameters = row.required("parameters");
    if (!parameters.is_object()) throw JsonInputError(row.child_path("parameters"), "expected an object");
    for (const auto& [path, value] : parameters.items()) {
      if (!value.is_number() && !value.is_string())
        throw JsonInputError(row.child_path("parameters") + "[\"" + path + "\"]",
                             "expected the number or the category of the swept parameter, got " + json_snippet(value));
    }
    row.string("estimator");
    if (const nlohmann::json* p = row.optional("estimator_params"); p && !p->is_object() && !p->is_null()) {
      throw JsonInputError(row.child_path("estimator_params"), "expected the estimator's parameters as an object");
    }
    row.integer("runs", 1, 1L << 40);
    const double fraction = row.number("converged_fraction");
    if (fraction < 0 || fraction > 1)
      throw JsonInputError(row.child_path("converged_fraction"), "expected a number in [0, 1]");
    if (row.has("velocity_band")) row.positive_number("velocity_band");
    row.integer("diverged_runs", 0, 1L << 40);
    check_summary(row.required("rejected_measurements"), row.child_path("rejected_measurements"));
    check_error_summaries(row.required("velocity"), row.child_path("velocity"));
    check_error_summaries(row.required("position"), row.child_path("position"));
    check_summary(row.required("chattering"), row.child_path("chattering"));
    if (const nlohmann::json* fallbacks = row.optional("implicit_fallbacks"))
      check_summary(*fallbacks, row.child_path("implicit_fallbacks"));
    row.finish();
  }
  return table;
}

}  // namespace

nlohmann::json parse_table(const std::string& text, const std::string& source_name) {
  return check_table(parse_json_text(text, source_name), source_name);
}

nlohmann::json load_table(const std::string& path) { return check_table(read_json_file(path), path); }

std::string table_markdown(const nlohmann::json& table) {
  const std::vector<TableColumn> columns = table_columns(table);
  const std::string unit_of_position = position_unit(table);
  bool any_rejected = false;
  bool any_window = false;
  for (const TableColumn& c : columns) {
    any_rejected = any_rejected || c.quantity == Quantity::kCount;
    any_window = any_window || c.metric == "rms_in_window";
  }
  std::ostringstream out;
  out << "# " << table.at("study").get<std::string>() << "\n\n";
  out << "Medians over " << table.at("seeds").at("count") << " seed(s), of the runs that did not diverge; "
      << "e2 = velocity error, e1 = position error; t_conv = velocity convergence time; chattering = TV(x̂2)/TV(x2) "
      << "after convergence" << (any_window ? "; win = over the scenario's metrics.window, converged or not" : "")
      << (any_rejected ? "; rejected = samples refused as NaN, Inf or out of range" : "") << ".\n";
  const std::vector<std::string> warnings = convergence_warnings(table);
  if (!warnings.empty()) out << "\n";
  for (const std::string& w : warnings) out << "> **Warning:** " << w << "\n";
  int current_grid = -1;
  for (const nlohmann::json& row : table.at("rows")) {
    const int g = row.at("grid_index").get<int>();
    if (g != current_grid) {
      current_grid = g;
      out << "\n";
      const std::vector<GridValue> point = grid_values(table, row);
      if (!point.empty()) {
        out << "**grid point " << g << ":**";
        for (std::size_t i = 0; i < point.size(); ++i) {
          out << (i ? ", " : " ") << point[i].name << " = "
              << (point[i].value.is_string() ? point[i].value.get<std::string>() : point[i].value.dump());
          if (!point[i].unit.empty()) out << " " << point[i].unit;
        }
        out << "\n\n";
      }
      out << "| estimator | converged |";
      for (const TableColumn& c : columns) out << " " << with_unit(c.heading, column_unit(c, unit_of_position)) << " |";
      out << "\n|---|---|";
      for (std::size_t i = 0; i < columns.size(); ++i) out << "---|";
      out << "\n";
    }
    out << "| " << row.at("estimator").get<std::string>() << " | " << converged_text(row) << " |";
    for (const TableColumn& c : columns)
      out << " " << format_statistic(column_summary(row, c), "median", c.format) << " |";
    out << "\n";
  }
  return out.str();
}

}  // namespace stobench
