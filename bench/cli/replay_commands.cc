// stobench replay: a logged closed loop simulated again from its reference with identified parameters
// (bench/identification/closed_loop_replay.h), with the relative errors of position and velocity, a
// trace per model and a summary JSON with provenance. See docs/identification.md.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/identification/closed_loop_replay.h"
#include "bench/identification/identification_source.h"
#include "bench/identification/log_estimation.h"
#include "bench/io/json_document.h"
#include "bench/io/provenance.h"
#include "bench/io/trace_csv.h"

namespace stobench {
namespace {

namespace fs = std::filesystem;

struct ReplayCommand {
  std::string log_path;
  std::vector<std::string> identifications;  ///< FILE[=LABEL]
  std::vector<std::string> parameters;       ///< LABEL=M,Fv,Fc,c
  double reference_cutoff = 100.0;
  int reference_order = 4;
  std::string out = std::string(kDefaultOutputRoot) + "/replay";
};

/// The label's text, checked to name a trace file.
std::string checked_label(const std::string& label, const std::string& option) {
  const bool plain =
      !label.empty() && label.front() != '.' &&
      label.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") == std::string::npos;
  if (!plain) {
    throw std::invalid_argument(option + ": the label \"" + label +
                                "\" cannot name a trace file; use letters, digits, '_', '-' and '.' (not first)");
  }
  return label;
}

/// --parameters LABEL=M,Fv,Fc,c
ReplayModel parameters_model(const std::string& text) {
  const std::string usage = "replay --parameters " + text +
                            ": expected LABEL=M,Fv,Fc,c (four numbers: the inertia, "
                            "the viscous and Coulomb coefficients and the offset)";
  const auto equals = text.find('=');
  if (equals == std::string::npos) throw std::invalid_argument(usage);
  ReplayModel m{.label = checked_label(text.substr(0, equals), "replay --parameters"), .source = "--parameters"};
  std::vector<double> values;
  std::stringstream list(text.substr(equals + 1));
  for (std::string cell; std::getline(list, cell, ',');) {
    std::size_t used = 0;
    try {
      values.push_back(std::stod(cell, &used));
    } catch (const std::exception&) {
      throw std::invalid_argument(usage + "; '" + cell + "' is not a number");
    }
    if (used != cell.size()) throw std::invalid_argument(usage + "; '" + cell + "' is not a number");
  }
  if (values.size() != 4) throw std::invalid_argument(usage + "; got " + std::to_string(values.size()) + " numbers");
  m.inertia = values[0];
  m.viscous = values[1];
  m.coulomb = values[2];
  m.offset = values[3];
  return m;
}

/// --identification FILE[=LABEL]: the identified joint of `stobench identify`.
ReplayModel identification_model(const std::string& text) {
  const auto equals = text.rfind('=');
  const std::string file = equals == std::string::npos ? text : text.substr(0, equals);
  const std::string label = equals == std::string::npos ? fs::path(file).stem().string() : text.substr(equals + 1);
  const IdentifiedModel model = read_identification(read_json_file(file), file);
  if (model.joints.size() != 1) {
    throw std::invalid_argument(file + ": " + std::to_string(model.joints.size()) +
                                " joints; a closed-loop replay takes a one-joint identification");
  }
  const IdentifiedJoint& j = model.joints.front();
  return {.label = checked_label(label, "replay --identification"),
          .source = file,
          .inertia = j.inertia,
          .viscous = j.viscous,
          .coulomb = j.coulomb,
          .offset = j.offset};
}

void replay(const ReplayCommand& o) {
  std::vector<ReplayModel> models;
  for (const std::string& text : o.identifications) models.push_back(identification_model(text));
  for (const std::string& text : o.parameters) models.push_back(parameters_model(text));
  if (models.empty()) {
    throw std::invalid_argument(
        "replay: no model to simulate; give --identification id.json (`stobench identify`) or --parameters "
        "LABEL=M,Fv,Fc,c");
  }
  for (std::size_t i = 0; i < models.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (models[i].label == models[j].label) {
        throw std::invalid_argument("replay: two models are labelled " + models[i].label + "; give each its own label");
      }
    }
  }
  const ClosedLoopLog c = read_closed_loop_log(o.log_path);
  const std::vector<double> velocity = zero_phase_reference_velocity(c.log, o.reference_cutoff, o.reference_order)[0];
  // The drive's state before the log is unknown: its first two outputs depend on it.
  constexpr std::size_t kDriveCheckSkip = 2;
  const double drive_error = drive_relative_error(c, kDriveCheckSkip);

  fs::create_directories(o.out);
  nlohmann::json runs = nlohmann::json::array();
  std::printf("%s: the drive on the logged positions gives the logged force within %.4g %%\n", o.log_path.c_str(),
              100.0 * drive_error);
  for (const ReplayModel& m : models) {
    const ClosedLoopReplay r = replay_closed_loop(c, m, velocity);
    const std::string trace = (fs::path(o.out) / (m.label + "_trace.csv")).string();
    const std::vector<TraceColumn> columns = {
        {"t", c.log.t},       {"q", c.log.q[0]}, {"q_sim", r.q},    {"qdot_reference", velocity},
        {"qdot_sim", r.qdot}, {"u", c.log.u[0]}, {"u_sim", r.force}};
    write_file_atomically(trace, columns_csv(columns));
    runs.push_back(
        {{"label", m.label},
         {"source", m.source},
         {"parameters", {{"inertia", m.inertia}, {"viscous", m.viscous}, {"coulomb", m.coulomb}, {"offset", m.offset}}},
         {"position_relative_error", r.position_relative_error},
         {"velocity_relative_error", r.velocity_relative_error},
         {"force_relative_error", r.force_relative_error},
         {"trace", fs::path(trace).filename().string()}});
    std::printf("  %-16s position %.4g %%, velocity %.4g %%, force %.4g %%; wrote %s\n", m.label.c_str(),
                100.0 * r.position_relative_error, 100.0 * r.velocity_relative_error, 100.0 * r.force_relative_error,
                trace.c_str());
  }
  const nlohmann::json summary = {
      {"schema", "stobench/replay/v1"},
      {"log", {{"path", o.log_path}, {"samples", c.log.samples()}, {"step", c.log.step}}},
      {"drive", c.drive.describe()},
      {"injected_voltage", c.injected_voltage.empty() ? "none" : "the log's pulses column, added to vir"},
      {"drive_against_log",
       {{"relative_error", drive_error},
        {"from_sample", kDriveCheckSkip},
        {"definition", "the drive's force from the logged positions and reference against the logged force"}}},
      {"reference_velocity",
       {{"filter",
         {{"kind", "butterworth_lowpass_filtfilt"}, {"order", o.reference_order}, {"cutoff_hz", o.reference_cutoff}}},
        {"derivative", "central differences of the filtered position"}}},
      {"relative_error", "||a - b|| / ||a|| over every sample, a measured (velocity: the reference), b simulated"},
      {"choices", replay_choices()},
      {"runs", runs},
      {"provenance", provenance_json()}};
  const std::string json_path = (fs::path(o.out) / "summary.json").string();
  write_file_atomically(json_path, summary.dump(2) + "\n");
  std::printf("wrote %s\n", json_path.c_str());
}

}  // namespace

void add_replay_commands(CLI::App& app) {
  auto o = std::make_shared<ReplayCommand>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "simulate a logged closed loop from its reference with identified parameters (docs/identification.md)");
  cmd->add_option("log", o->log_path,
                  "the log (t, q, u, qg [, pulses]; the drive's gains in its leading JSON comment, as "
                  "bench/datasets/emps.py writes them)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--identification", o->identifications,
                  "FILE[=LABEL] (repeatable): the joint identified by `stobench identify`; LABEL defaults to the "
                  "file's stem");
  cmd->add_option("--parameters", o->parameters,
                  "LABEL=M,Fv,Fc,c (repeatable): a joint M q'' + Fv q' + Fc sign(q') + c = u given by its values");
  cmd->add_option("--reference-cutoff", o->reference_cutoff,
                  "the reference velocity's Butterworth cutoff [Hz] (zero-phase, as estimate --reference zero_phase)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--reference-order", o->reference_order, "the reference velocity's Butterworth order (even)")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->callback([o] { replay(*o); });
}

}  // namespace stobench
