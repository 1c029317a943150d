// stobench stick-slip: one run of the classic stick-slip rig (plants/stick_slip_rig.h), with
// Coulomb + stiction or LuGre friction, written as a trace CSV and a JSON summary whose measured
// stick and slip durations sit next to the analytic ones of the Coulomb limit cycle.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/io/provenance.h"
#include "stobench/plants/lugre_friction.h"
#include "stobench/plants/open_loop_inputs.h"
#include "stobench/plants/sampled_run.h"
#include "stobench/plants/stick_slip_rig.h"

namespace stobench {
namespace {

enum class RigLaw { kCoulomb, kLuGre };

struct StickSlipConfig {
  RigLaw law = RigLaw::kCoulomb;
  double mass = 1.0;
  double stiffness = 2.0;
  double drive_velocity = 0.1;   ///< slow enough that LuGre's σ2 damping does not quench the cycle
  double coulomb = 1.0;          ///< Fc (for LuGre: its Coulomb level)
  double static_friction = 1.5;  ///< Fs (for LuGre: its static level)
  double delta = 1e-4;
  double duration = 25.0;
  int trace_stride = 50;

  nlohmann::json describe() const {
    return {{"law", law == RigLaw::kCoulomb ? "coulomb_viscous" : "lugre"},
            {"mass", mass},
            {"stiffness", stiffness},
            {"drive_velocity", drive_velocity},
            {"coulomb", coulomb},
            {"static_friction", static_friction},
            {"delta", delta},
            {"duration", duration}};
  }
};

/// Stick/slip phases from the sampled truth: stuck while |q̇| <= threshold (0 for the Coulomb
/// law, whose stuck mode holds q̇ = 0 exactly; for LuGre, whose pre-sliding creeps, 1e-3 v_d).
nlohmann::json measured_phases(const SampledRun<1>& run, double threshold) {
  std::vector<double> starts_of_slip, starts_of_stick;
  bool stuck = true;
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    const bool now_stuck = std::abs(run.truth[k].qdot[0]) <= threshold;
    if (now_stuck != stuck) (now_stuck ? starts_of_stick : starts_of_slip).push_back(run.samples[k].t);
    stuck = now_stuck;
  }
  nlohmann::json stick = nlohmann::json::array(), slip = nlohmann::json::array();
  for (std::size_t i = 0; i < starts_of_stick.size(); ++i) {
    slip.push_back(starts_of_stick[i] - starts_of_slip[i]);
    if (i + 1 < starts_of_slip.size()) stick.push_back(starts_of_slip[i + 1] - starts_of_stick[i]);
  }
  return {{"slip_starts", starts_of_slip}, {"stick_durations", stick}, {"slip_durations", slip}};
}

template <class Rig>
void run_rig(const Rig& rig, const StickSlipConfig& c, const std::string& out_dir) {
  rig.validate();
  const SampledRun<1> run =
      simulate_sampled(rig, StepInput<1>{.amplitude = 0.0}, Estimate<1>{}, {.delta = c.delta, .duration = c.duration});
  std::ostringstream csv;
  csv.precision(17);
  csv << "t,q,qdot,spring_force\n";
  for (std::size_t k = 0; k < run.samples.size(); k += static_cast<std::size_t>(c.trace_stride)) {
    const double t = run.samples[k].t;
    csv << t << ',' << run.truth[k].q[0] << ',' << run.truth[k].qdot[0] << ','
        << rig.drive_forces(t)[0] - rig.stiffness * run.truth[k].q[0] << '\n';
  }
  // The Coulomb + stiction limit cycle (stick_slip_rig.h).
  const double omega = std::sqrt(c.stiffness / c.mass);
  const double drop = c.static_friction - c.coulomb;
  const nlohmann::json analytic = {
      {"first_stick", c.static_friction / (c.stiffness * c.drive_velocity)},
      {"stick_duration", 2.0 * drop / (c.stiffness * c.drive_velocity)},
      {"slip_duration",
       (2.0 * std::numbers::pi - 2.0 * std::atan(omega * drop / (c.stiffness * c.drive_velocity))) / omega}};
  const double stuck_threshold = c.law == RigLaw::kCoulomb ? 0.0 : 1e-3 * std::abs(c.drive_velocity);
  const nlohmann::json results = {
      {"plant", rig.describe()}, {"measured", measured_phases(run, stuck_threshold)}, {"analytic_coulomb", analytic}};
  const std::filesystem::path dir(out_dir);
  std::filesystem::create_directories(dir);
  write_file_atomically((dir / "trace.csv").string(), csv.str());
  const nlohmann::json doc = {
      {"kind", "stick_slip"}, {"provenance", provenance_json()}, {"config", c.describe()}, {"results", results}};
  write_file_atomically((dir / "stick_slip.json").string(), doc.dump(2) + "\n");
  std::printf("stick-slip rig (%s friction), %g s\n", c.law == RigLaw::kCoulomb ? "Coulomb + stiction" : "LuGre",
              c.duration);
  std::printf("  analytic (Coulomb): stick %.4f s, slip %.4f s\n", analytic["stick_duration"].get<double>(),
              analytic["slip_duration"].get<double>());
  std::printf("  measured: stick %s s, slip %s s\n", results["measured"]["stick_durations"].dump().c_str(),
              results["measured"]["slip_durations"].dump().c_str());
  std::printf("  wrote %s and %s\n", (dir / "trace.csv").c_str(), (dir / "stick_slip.json").c_str());
}

void run_stick_slip(const StickSlipConfig& c, const std::string& out_dir) {
  require(c.trace_stride >= 1, "--trace-stride must be >= 1");
  if (c.law == RigLaw::kCoulomb) {
    run_rig(StickSlipRig{.mass = c.mass,
                         .stiffness = c.stiffness,
                         .drive_velocity = c.drive_velocity,
                         .joint_friction = {.coulomb = c.coulomb, .static_friction = c.static_friction}},
            c, out_dir);
  } else {
    LuGreFriction law;
    law.steady_state.coulomb = c.coulomb;
    law.steady_state.static_friction = c.static_friction;
    run_rig(
        BasicStickSlipRig<LuGreFriction>{
            .mass = c.mass, .stiffness = c.stiffness, .drive_velocity = c.drive_velocity, .joint_friction = law},
        c, out_dir);
  }
}

struct StickSlipOptions {
  StickSlipConfig config;
  std::string out = std::string(kDefaultOutputRoot) + "/stick_slip";
};

}  // namespace

void add_plant_commands(CLI::App& app) {
  auto o = std::make_shared<StickSlipOptions>();
  CLI::App* cmd = app.add_subcommand("stick-slip", "one run of the stick-slip rig: trace.csv and stick_slip.json");
  StickSlipConfig& c = o->config;
  cmd->add_option("--law", c.law, "friction law: coulomb (with stiction) or lugre")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, RigLaw>{{"coulomb", RigLaw::kCoulomb}, {"lugre", RigLaw::kLuGre}}, CLI::ignore_case));
  cmd->add_option("--mass", c.mass, "m [kg]")->capture_default_str();
  cmd->add_option("--stiffness", c.stiffness, "k [N/m]")->capture_default_str();
  cmd->add_option("--drive-velocity", c.drive_velocity, "v_d [m/s]")->capture_default_str();
  cmd->add_option("--coulomb", c.coulomb, "Fc [N]")->capture_default_str();
  cmd->add_option("--static", c.static_friction, "Fs [N]")->capture_default_str();
  cmd->add_option("--delta", c.delta, "sampling interval [s]")->capture_default_str();
  cmd->add_option("--duration", c.duration, "simulated time [s]")->capture_default_str();
  cmd->add_option("--trace-stride", c.trace_stride, "write every k-th sample")->capture_default_str();
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  cmd->callback([o] { run_stick_slip(o->config, o->out); });
}

}  // namespace stobench
