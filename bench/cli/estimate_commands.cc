// stobench estimate: estimators run on a recorded log (bench/identification/log_estimation.h),
// with their traces, a summary JSON with provenance and its Markdown table. See
// docs/identification.md.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/identification/identification_source.h"
#include "bench/identification/log_estimation.h"
#include "bench/io/json_document.h"
#include "bench/io/provenance.h"
#include "bench/io/trace_csv.h"
#include "bench/registry/estimator_set.h"
#include "bench/study/scenario.h"
#include "stobench/estimators/parameter_checks.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

struct EstimateCommand {
  std::string log_path;
  std::string estimators;  ///< comma-separated names (labels with --scenario); empty: all
  std::string scenario;    ///< the estimators, their parameters and models, as `run` reads them
  std::vector<std::string> identifications;
  std::string out = std::string(kDefaultOutputRoot) + "/estimate";
  int stride = 1;
  std::vector<double> window;  ///< t0, t1
  std::string reference = "auto";
  double reference_cutoff = 100.0;
  int reference_order = 4;
  double max_lag = 0.1;
  std::optional<double> noise_std;  ///< the rules' noise level; default: the identification's residual σ
};

/// The scenario the estimators come from: the --scenario file, or one built from the log and the
/// first identification file; then every --identification applied as `run` applies it.
nlohmann::json estimators_scenario(const EstimateCommand& o, const MotionLog& log, std::vector<double>& input_offset,
                                   std::string& source) {
  nlohmann::json document;
  bool takes_identification = true;  // a scenario's estimators take every --identification, as in run
  if (!o.scenario.empty()) {
    source = o.scenario;
    document = read_json_file(o.scenario);
  } else {
    const std::vector<std::string> names = parse_estimator_list(o.estimators);
    if (o.identifications.empty()) {
      throw std::invalid_argument(
          "estimate: no gains for " + names.front() +
          ": give --identification id.json (`stobench identify` on this log: the gains and model of the identified "
          "joint) or --scenario S.json (the estimators with their params, as `run` reads them)");
    }
    const IdentificationUse first = parse_identification_use(o.identifications.front());
    const IdentifiedModel model = read_identification(read_json_file(first.file), first.file);
    document = log_scenario(log, names, model, o.noise_std);
    for (const IdentifiedJoint& j : model.joints) input_offset.push_back(j.offset);
    source = "the scenario of " + o.log_path + " and " + first.file;
    // Only super_twisting and levant take gains from the file; the others have their rules already.
    takes_identification = std::any_of(names.begin(), names.end(),
                                       [](const std::string& n) { return n == "super_twisting" || n == "levant"; });
  }
  if (!takes_identification) return document;
  for (const std::string& text : o.identifications) {
    const IdentificationUse use = parse_identification_use(text);
    document = apply_identification(document, source, read_json_file(use.file), use);
  }
  return document;
}

/// t, the measured q, q̂, q̂̇ and, where there are, the reference velocity and ξ̂, at every stride-th sample.
std::string trace_csv(const MotionLog& log, const LogEstimatorRun& run,
                      const std::vector<std::vector<double>>* reference, int stride) {
  const int joints = static_cast<int>(run.q_hat.size());
  std::vector<std::pair<std::string, const std::vector<std::vector<double>>*>> quantities = {
      {"q", &log.q}, {"q_hat", &run.q_hat}, {"qdot_hat", &run.qdot_hat}};
  if (reference) quantities.emplace_back("qdot_reference", reference);
  if (!run.unknown_acceleration_hat.empty()) quantities.emplace_back("xi_hat", &run.unknown_acceleration_hat);
  std::vector<TraceColumn> columns = {{"t", log.t}};
  for (const auto& [name, values] : quantities) {
    for (int j = 0; j < joints; ++j) columns.push_back({coordinate_column(name, j, joints), (*values)[j]});
  }
  return columns_csv(columns, static_cast<std::size_t>(stride));
}

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string cell(double v, const char* format) {
  if (!std::isfinite(v)) return "—";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

std::string markdown(const std::vector<LogEstimatorRun>& runs, const std::string& reference_kind) {
  std::ostringstream out;
  if (reference_kind == "none") {
    out << "No reference velocity: the log has no qdot column and none was asked for (`--reference zero_phase`); "
           "only the traces and the cost per step.\n\n| estimator | ns/step |\n|---|---:|\n";
    for (const LogEstimatorRun& r : runs) out << "| " << r.label << " | " << cell(r.ns_per_step, "%.0f") << " |\n";
    return out.str();
  }
  // Run's band metrics only against a true velocity (a simulated log); against a non-causal reference the
  // window's metrics say it all.
  const bool truth = reference_kind == "log";
  const LogEstimatorRun& first = runs.front();
  out << "Velocity estimates against the reference (" << reference_kind << ") over t in [";
  if (first.reference) out << first.reference->window_start << ", " << first.reference->window_end;
  out << "] s.\n\n| estimator | RMS | max | lag [ms] | chattering |"
      << (truth ? " convergence [s] | RMS after conv. |" : "") << " ns/step |\n|---|---:|---:|---:|---:|"
      << (truth ? "---:|---:|" : "") << "---:|\n";
  for (const LogEstimatorRun& r : runs) {
    out << "| " << r.label << " | ";
    if (!r.reference) {
      out << "diverged | | | |" << (truth ? " | |" : "") << " " << cell(r.ns_per_step, "%.0f") << " |\n";
      continue;
    }
    out << cell(r.reference->rms, "%.4g") << " | " << cell(r.reference->max, "%.4g") << " | "
        << cell(1e3 * r.reference->lag, "%.1f") << " | " << cell(r.reference->chattering, "%.3g") << " | ";
    if (truth) {
      const ErrorMetrics& v = r.outcome->velocity;
      out << (v.convergence_time ? cell(*v.convergence_time, "%.4g") : std::string("never")) << " | "
          << cell(v.rms_after_convergence, "%.4g") << " | ";
    }
    out << cell(r.ns_per_step, "%.0f") << " |\n";
  }
  return out.str();
}

void estimate(const EstimateCommand& o) {
  require(o.stride >= 1, "estimate --stride must be >= 1, got " + std::to_string(o.stride));
  const MotionLog log = read_log_csv(o.log_path);
  std::vector<double> input_offset;
  std::string source;
  const nlohmann::json document = estimators_scenario(o, log, input_offset, source);
  const Scenario scenario = parse_scenario(document, source);
  if (scenario.grid.size() > 1) {
    throw JsonInputError(source + ": $.sweep", "estimate runs one case on a log; remove the sweep");
  }
  const CaseSpec c = parse_case(scenario.grid.front().scenario, source + ": $");
  for (const EstimatorSpec& e : c.estimators) {
    // A label names its trace file in --out: nothing that could leave it.
    const bool plain =
        !e.label.empty() && e.label.front() != '.' && std::all_of(e.label.begin(), e.label.end(), [](unsigned char ch) {
          return std::isalnum(ch) || ch == '_' || ch == '-' || ch == '.';
        });
    if (!plain) {
      throw JsonInputError(e.path + ".label", "\"" + e.label +
                                                  "\" cannot name a trace file; use letters, digits, '_', '-' "
                                                  "and '.' (not first)");
    }
  }

  LogEstimationOptions options;
  if (!o.scenario.empty() && !o.estimators.empty() && o.estimators != "all") {
    std::stringstream list(o.estimators);
    for (std::string label; std::getline(list, label, ',');) options.labels.push_back(label);
  }
  options.input_offset = input_offset;
  if (!o.window.empty()) {
    if (o.window.size() != 2 || !(o.window[0] < o.window[1])) {
      throw std::invalid_argument("estimate --window: expected T0,T1 with T0 < T1 (seconds of the log)");
    }
    options.window = std::pair{o.window[0], o.window[1]};
  }
  options.max_lag = o.max_lag;

  std::string reference_kind = o.reference;
  std::vector<std::vector<double>> reference;
  if (reference_kind == "auto") reference_kind = log.qdot.empty() ? "none" : "log";
  if (reference_kind == "log") {
    if (log.qdot.empty()) {
      throw std::invalid_argument("estimate --reference log: " + o.log_path +
                                  " has no qdot column; use --reference zero_phase for a non-causal reference");
    }
    reference = log.qdot;
  }
  nlohmann::json reference_json = {{"kind", reference_kind}};
  if (reference_kind == "zero_phase") {
    reference = zero_phase_reference_velocity(log, o.reference_cutoff, o.reference_order);
    reference_json["filter"] = {
        {"kind", "butterworth_lowpass_filtfilt"}, {"order", o.reference_order}, {"cutoff_hz", o.reference_cutoff}};
    reference_json["derivative"] = "central differences of the filtered position";
  }
  if (reference_kind == "none") {
    std::printf(
        "%s has no velocity column: no errors can be computed (--reference zero_phase gives a non-causal "
        "reference); writing the traces only\n",
        o.log_path.c_str());
  }
  const std::vector<LogEstimatorRun> runs =
      estimate_on_log(c, log, reference_kind == "none" ? nullptr : &reference, options);

  fs::create_directories(o.out);
  nlohmann::json estimators = nlohmann::json::array();
  for (const LogEstimatorRun& r : runs) {
    const std::string trace = (fs::path(o.out) / (r.label + "_trace.csv")).string();
    write_file_atomically(trace, trace_csv(log, r, reference_kind == "none" ? nullptr : &reference, o.stride));
    nlohmann::json e = {{"label", r.label},
                        {"name", r.name},
                        {"params", r.params},
                        {"steps", r.steps},
                        {"rejected_measurements", r.rejected_measurements},
                        {"ns_per_step", r.ns_per_step},
                        {"trace", fs::path(trace).filename().string()}};
    if (r.outcome) {
      e["diverged"] = r.outcome->diverged;
      e["velocity"] = to_json(r.outcome->velocity);
      e["position_against_measurement"] = to_json(r.outcome->position);
      e["chattering_after_convergence"] = number_or_null(r.outcome->chattering);
    }
    if (r.reference) e["reference_metrics"] = to_json(*r.reference);
    estimators.push_back(std::move(e));
    std::printf("  %-16s wrote %s\n", r.label.c_str(), trace.c_str());
  }
  const nlohmann::json summary = {
      {"schema", "stobench/estimate/v1"},
      {"log", {{"path", o.log_path}, {"samples", log.samples()}, {"step", log.step}, {"joints", log.joints()}}},
      {"reference", reference_json},
      {"trace_stride", o.stride},
      {"input_offset", input_offset},
      {"scenario", scenario.grid.front().scenario},
      {"estimators", estimators},
      {"provenance", provenance_json()}};
  const std::string json_path = (fs::path(o.out) / "summary.json").string();
  const std::string md_path = (fs::path(o.out) / "summary.md").string();
  write_file_atomically(json_path, summary.dump(2) + "\n");
  write_file_atomically(md_path, markdown(runs, reference_kind));
  std::printf("wrote %s and %s\n", json_path.c_str(), md_path.c_str());
}

}  // namespace

void add_estimate_commands(CLI::App& app) {
  auto o = std::make_shared<EstimateCommand>();
  CLI::App* cmd = app.add_subcommand("estimate", "run estimators on a recorded log (docs/identification.md)");
  cmd->add_option("log", o->log_path, "the log (CSV: t, q, u [, qdot]; the format of identify)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--estimators", o->estimators,
                  "comma-separated estimator names (with --scenario: labels of its estimators); default: all");
  cmd->add_option("--scenario", o->scenario,
                  "a scenario file whose plant gives the nominal model and whose estimators (with their params) run, "
                  "as `run` builds them")
      ->check(CLI::ExistingFile);
  cmd->add_option(
      "--identification", o->identifications,
      "FILE[=LABEL[:condition5|levant]] (repeatable): gains and model from `stobench identify`, as for run; "
      "without --scenario the first file also gives the model and the rules' f+ and noise");
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->add_option("--stride", o->stride, "write every k-th sample to the traces")->capture_default_str();
  cmd->add_option("--window", o->window, "T0,T1: the time window of the reference metrics [s]")->delimiter(',');
  cmd->add_option("--reference", o->reference,
                  "the reference velocity: log (its qdot column), zero_phase (the non-causal filtered central "
                  "difference), none; auto: log when there is a qdot column")
      ->check(CLI::IsMember({"auto", "log", "zero_phase", "none"}))
      ->capture_default_str();
  cmd->add_option("--reference-cutoff", o->reference_cutoff, "zero_phase: the Butterworth cutoff [Hz]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--reference-order", o->reference_order, "zero_phase: the Butterworth order (even)")
      ->capture_default_str();
  cmd->add_option("--max-lag", o->max_lag, "the largest lag the cross-correlation tries [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--noise-std", o->noise_std,
                  "without --scenario: the position noise sigma the tuning rules use (an encoder's: its resolution / "
                  "sqrt(12)); default: the identification's robust sigma of its position residuals")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] { estimate(*o); });
}

}  // namespace stobench
