#include "bench/identification/closed_loop_replay.h"

#include <cmath>
#include <stdexcept>

#include "bench/io/json_document.h"
#include "bench/io/json_reader.h"
#include "stobench/estimators/parameter_checks.h"
#include "stobench/plants/coulomb_viscous_friction.h"
#include "stobench/plants/friction_joint.h"

namespace stobench {
namespace {

constexpr const char* kGainsHint =
    "; a log of bench/datasets/emps.py carries them, else write them before the header as a '#' comment holding "
    "{\"kp_per_s\": ..., \"kv_V_s_per_m\": ..., \"gtau_N_per_V\": ..., \"vir_limit_V\": ...}";

CascadedPositionDrive drive_of(const MotionLog& log, const std::string& path) {
  if (log.comment.empty()) {
    throw std::invalid_argument(path + ": no leading comment with the drive's gains" + std::string(kGainsHint));
  }
  const std::string source = path + " (its leading comment)";
  try {
    const nlohmann::json gains = parse_json_text(log.comment, source);
    JsonObjectReader r(gains, source + ": $");
    return {.position_gain = r.positive_number("kp_per_s"),
            .velocity_gain = r.positive_number("kv_V_s_per_m"),
            .force_per_volt = r.positive_number("gtau_N_per_V"),
            .voltage_limit = r.positive_number("vir_limit_V"),
            .period = log.step};
  } catch (const JsonInputError& e) {
    throw JsonInputError(e.path(), std::string(e.what()).substr(e.path().size() + 2) + kGainsHint);
  }
}

}  // namespace

ClosedLoopLog read_closed_loop_log(const std::string& path) {
  LogReadOptions options;
  options.extra_columns = {"qg", "pulses"};
  ClosedLoopLog c{.log = read_log_csv(path, options)};
  if (c.log.joints() != 1) {
    throw std::invalid_argument(path + ": " + std::to_string(c.log.joints()) +
                                " joints; a closed-loop replay takes a one-joint log (t, q, u, qg)");
  }
  const auto reference = c.log.extra.find("qg");
  if (reference == c.log.extra.end()) {
    throw std::invalid_argument(path +
                                ": no column qg, the loop's reference position; a replay drives the loop with it "
                                "(a log of bench/datasets/emps.py has it as `qg [m]`)");
  }
  c.reference = reference->second;
  if (const auto pulses = c.log.extra.find("pulses"); pulses != c.log.extra.end()) c.injected_voltage = pulses->second;
  c.drive = drive_of(c.log, path);
  return c;
}

double relative_error(const std::vector<double>& a, const std::vector<double>& b) {
  double difference = 0.0, norm = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    difference += (a[k] - b[k]) * (a[k] - b[k]);
    norm += a[k] * a[k];
  }
  return std::sqrt(difference / norm);
}

double drive_relative_error(const ClosedLoopLog& c, std::size_t skip) {
  const std::vector<double>& q = c.log.q[0];
  require(skip < q.size(), "drive check: skips every sample of the log");
  CascadedPositionDriveLoop loop(c.drive);
  loop.reset(q.front(), 0.0);
  std::vector<double> logged, computed;
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double vir = loop.step(c.reference[k], q[k], c.injected_voltage.empty() ? 0.0 : c.injected_voltage[k]);
    if (k < skip) continue;
    logged.push_back(c.log.u[0][k]);
    computed.push_back(loop.force(vir));
  }
  return relative_error(logged, computed);
}

ClosedLoopReplay replay_closed_loop(const ClosedLoopLog& c, const ReplayModel& model,
                                    const std::vector<double>& reference_velocity) {
  require(reference_velocity.size() == c.reference.size(), "replay: one reference velocity per sample is needed");
  const FrictionJoint<CoulombViscousFriction> joint{
      .inertia = model.inertia,
      .offset = model.offset,
      .joint_friction = {.coulomb = model.coulomb, .viscous = model.viscous}};
  try {
    joint.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("replay: the model " + model.label + " (" + model.source + "): " + e.what());
  }
  const Estimate<1> x0{Vec<1>(c.log.q[0].front()), Vec<1>(reference_velocity.front())};
  const SampledRun<1> replay = replay_drive(joint, c.drive, c.reference, c.injected_voltage, x0);
  ClosedLoopReplay r{.model = model};
  for (std::size_t k = 0; k < replay.truth.size(); ++k) {
    r.q.push_back(replay.truth[k].q[0]);
    r.qdot.push_back(replay.truth[k].qdot[0]);
    r.force.push_back(replay.samples[k].u[0]);
  }
  r.position_relative_error = relative_error(c.log.q[0], r.q);
  r.velocity_relative_error = relative_error(reference_velocity, r.qdot);
  r.force_relative_error = relative_error(c.log.u[0], r.force);
  return r;
}

nlohmann::json replay_choices() {
  return {{"initial_state",
           "the log's first position at the reference velocity's first value; the drive's filter as if it had moved "
           "at that velocity before"},
          {"drive_measurement", "the simulated position, exactly (no encoder quantization)"},
          {"force", "gtau vir held over each sample interval (zero-order hold)"},
          {"dry_friction_at_zero_velocity",
           "set-valued: the joint sticks while the force it needs to stay at rest is within Fc (event-driven)"},
          {"integrator", TruthIntegratorOptions{}.describe()}};
}

}  // namespace stobench
