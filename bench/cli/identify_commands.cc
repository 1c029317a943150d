// stobench identify, idim, simulate-log: from a logged run to friction parameters, f+ and gains
// (identification/friction_identification.h), the inverse-dynamics least-squares reference fit
// (identification/inverse_dynamics_fit.h), and logs of a scenario's plant made without hardware
// (bench/identification/identification_logs.h). See docs/identification.md.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/cli/commands.h"
#include "bench/identification/identification_logs.h"
#include "bench/identification/identification_source.h"
#include "bench/io/json_document.h"
#include "bench/io/provenance.h"
#include "bench/study/scenario.h"
#include "identification/friction_identification.h"
#include "identification/inverse_dynamics_fit.h"

namespace stobench {
namespace {

struct IdentifyCommand {
  std::string log_path;
  std::string out = "id.json";
  std::string fit_csv_path;   ///< empty: next to --out, "<stem>_fit.csv"
  long fit_csv_rows = 20000;  ///< the fit trace's most rows: a long log's is strided to them (0: every sample)
  IdentificationOptions options;
  LogReadOptions read;
  bool known_inertia = false;
  bool accept_no_convergence = false;
  bool compare_laws = true;
};

/// Every solve that stopped at its iteration cap is a warning on standard error; an estimate that
/// comes from such a solve fails the command (after its files are written, so nothing is lost)
/// unless the user accepts it.
void check_convergence(const Identification& id, const IdentifyCommand& c) {
  std::string unconverged;
  for (const JointIdentification& j : id.joints) {
    for (const FitStage& s : j.stages) {
      if (s.converged) continue;
      std::fprintf(stderr, "stobench identify: warning: joint %d: the solve '%s' stopped without converging (%s)\n",
                   j.joint, s.name.c_str(), s.termination.c_str());
    }
    if (!j.estimate_converged()) unconverged += (unconverged.empty() ? "" : ", ") + std::to_string(j.joint);
  }
  if (unconverged.empty() || c.accept_no_convergence) return;
  throw std::runtime_error(
      "identify: the estimate of joint(s) " + unconverged + " comes from a solve that did not converge (written to " +
      c.out + " with \"estimate_converged\": false); raise --max-iterations (now " +
      std::to_string(id.options.max_iterations) + "), or pass --accept-no-convergence to keep such an estimate");
}

void print_summary(const Identification& id, const MotionLog& log) {
  std::printf("friction identification (%s, loss %s): %ld samples, %d joint(s), step %.6g s, %.3f s\n",
              to_string(id.options.model), to_string(id.options.loss), log.samples(), log.joints(), log.step,
              id.seconds);
  for (const JointIdentification& j : id.joints) {
    std::printf(" joint %d (%ld of %ld segments sliding, position residual rms %.3g rad, robust sigma %.3g rad)\n",
                j.joint, j.sliding_segments, j.segments, j.position_residuals.rms, j.position_residuals.robust_sigma);
    std::printf(
        "   standard errors: classical, and robust (the sandwich over %ld clusters, which holds when the law is "
        "not the joint's)\n",
        j.robust_clusters);
    for (const ParameterEstimate& p : j.parameters) {
      if (p.fitted || p.name == "static_friction") {
        std::printf("   %-22s %14.8g  +- %.3g (robust +- %.3g)%s\n", p.name.c_str(), p.value, p.standard_error,
                    p.robust_standard_error.value_or(0.0), p.fitted ? "" : "  (derived)");
      }
    }
    if (j.whiteness.tested) {
      std::printf("   residual whiteness: Ljung-Box Q = %.4g over %d lags, p = %.3g; lag-1 autocorrelation %.3f\n",
                  j.whiteness.statistic, j.whiteness.lags, j.whiteness.p_value, j.whiteness.lag1_autocorrelation);
    }
    for (const LawFit& law : j.laws) {
      if (law.error.empty()) {
        std::printf("   law %-16s BIC %.6g (%d parameters, %ld samples)\n", law.model.c_str(), law.bic, law.parameters,
                    law.samples);
      } else {
        std::printf("   law %-16s not fitted: %s\n", law.model.c_str(), law.error.c_str());
      }
    }
    const FPlusBound& f = j.f_plus;
    std::printf("   f+ = %.6g over |qdot| <= %.4g (k = %g standard errors; %.6g at the estimate):\n", f.total,
                f.velocity_range, id.options.k_sigma, f.at_estimate);
    std::printf(
        "        unknown friction %.4g + residual margin %.4g + velocity mismatch %.4g + nominal uncertainty %.4g\n",
        f.unknown_friction, f.residual_margin, f.velocity_mismatch, f.nominal_uncertainty);
    std::printf("        (the model error the log shows: up to %.4g, reference noise %.3g)\n", f.observed_unknown,
                f.reference_noise);
    std::printf("   largest |qddot| along the log by the identified model %.4g (the L of Levant's differentiator)\n",
                f.acceleration_bound);
    for (const GainRecommendation& g : j.gains) {
      std::printf("   gains (%s): alpha = %.6g, lambda = %.6g; condition (5) with q = %g %s (margin %+.3f)\n",
                  g.rule.c_str(), g.gains.alpha, g.gains.lambda, id.options.q,
                  g.check.satisfied ? "satisfied" : "NOT satisfied", g.check.margin);
    }
  }
}

void run_identify(const IdentifyCommand& c) {
  const MotionLog log = read_log_csv(c.log_path, c.read);
  IdentificationOptions options = c.options;
  options.fit_inertia = !c.known_inertia;
  FitProgressLines progress(stderr);  // a long fit's progress on standard error, a line every 5 s
  options.progress = std::ref(progress);
  Identification id = identify(log, options);
  if (c.compare_laws) compare_laws(log, id);
  print_summary(id, log);
  for (const std::string& w : id.warnings) std::fprintf(stderr, "stobench identify: warning: %s\n", w.c_str());
  const nlohmann::json doc = {
      {"schema", kIdentificationSchema},
      {"kind", "friction_identification"},
      {"provenance", provenance_json()},
      {"log", {{"path", c.log_path}, {"samples", log.samples()}, {"joints", log.joints()}, {"step", log.step}}},
      {"results", to_json(id)}};
  const std::filesystem::path out(c.out);
  const std::string fit_path =
      c.fit_csv_path.empty() ? (out.parent_path() / (out.stem().string() + "_fit.csv")).string() : c.fit_csv_path;
  // The fit trace first: id.json, the file a user acts on, appears only when everything worked.
  const long stride = c.fit_csv_rows == 0 ? 1 : fit_csv_stride(log.samples(), c.fit_csv_rows);
  std::string fit;
  for (const JointIdentification& j : id.joints) {
    fit += (log.joints() > 1 ? "# joint " + std::to_string(j.joint) + "\n" : std::string()) + fit_csv(log, j, stride);
  }
  write_file_atomically(fit_path, fit);
  write_file_atomically(c.out, doc.dump(2) + "\n");
  std::printf(" wrote %s and %s\n", c.out.c_str(), fit_path.c_str());
  check_convergence(id, c);
}

struct IdimCommand {
  std::string log_path;
  std::vector<std::string> validation_logs;
  std::string out = "idim.json";
  InverseDynamicsOptions options;
  LogReadOptions read;
};

void run_idim(const IdimCommand& c) {
  const MotionLog log = read_log_csv(c.log_path, c.read);
  std::vector<MotionLog> validation;
  for (const std::string& path : c.validation_logs) validation.push_back(read_log_csv(path, c.read));
  std::printf(
      "inverse dynamics least squares (Butterworth order %d at %g Hz, filtfilt; %d edge samples; decimation "
      "%d): %ld samples, %d joint(s)\n",
      c.options.filter_order, c.options.cutoff, c.options.edge_samples, c.options.decimation, log.samples(),
      log.joints());
  nlohmann::json joints = nlohmann::json::array();
  for (int j = 0; j < log.joints(); ++j) {
    const InverseDynamicsFit fit = inverse_dynamics_fit(log, j, c.options);
    std::printf(" joint %d (%ld rows; relative force error %.4g %%)\n", j, fit.rows, 100.0 * fit.relative_error);
    for (const ParameterEstimate& p : fit.parameters) {
      std::printf("   %-10s %14.8g  +- %.3g\n", p.name.c_str(), p.value, p.standard_error);
    }
    nlohmann::json joint = to_json(fit);
    joint["validation"] = nlohmann::json::array();
    for (std::size_t v = 0; v < validation.size(); ++v) {
      const double error = inverse_dynamics_relative_error(validation[v], fit, c.options);
      std::printf("   on %s: relative force error %.4g %%\n", c.validation_logs[v].c_str(), 100.0 * error);
      joint["validation"].push_back({{"log", c.validation_logs[v]}, {"relative_error", error}});
    }
    joints.push_back(joint);
  }
  const nlohmann::json doc = {
      {"schema", "stobench/idim/v1"},
      {"kind", "inverse_dynamics_identification"},
      {"provenance", provenance_json()},
      {"log", {{"path", c.log_path}, {"samples", log.samples()}, {"joints", log.joints()}, {"step", log.step}}},
      {"options", c.options.describe()},
      {"joints", joints}};
  write_file_atomically(c.out, doc.dump(2) + "\n");
  std::printf(" wrote %s\n", c.out.c_str());
}

struct SimulateLogCommand {
  std::string scenario;
  std::string out = "log.csv";
  std::optional<double> delta, duration, noise, quantization;
  SimulatedLogOptions options;
};

/// The scenario document named by c.scenario (a file, or a built-in name), with the command
/// line's overrides put in place.
nlohmann::json simulate_log_scenario(const SimulateLogCommand& c) {
  nlohmann::json doc;
  if (std::filesystem::exists(c.scenario)) {
    doc = read_json_file(c.scenario);
  } else if (std::optional<nlohmann::json> built_in = built_in_log_scenario(c.scenario)) {
    doc = *built_in;
  } else {
    std::string names;
    for (const std::string& n : built_in_log_scenario_names()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("simulate-log: \"" + c.scenario +
                                "\" is neither a scenario file nor a built-in name (" + names + ")");
  }
  // Each override goes into its section, unless the section is not an object: parse_scenario
  // then reports it at its path.
  const auto section = [&doc](const char* name) -> nlohmann::json* {
    if (!doc.is_object()) return nullptr;
    nlohmann::json& s = doc[name];
    if (s.is_null()) s = nlohmann::json::object();
    return s.is_object() ? &s : nullptr;
  };
  if (nlohmann::json* sampling = c.delta || c.duration ? section("sampling") : nullptr) {
    if (c.delta) (*sampling)["delta"] = *c.delta;
    if (c.duration) (*sampling)["duration"] = *c.duration;
  }
  if (nlohmann::json* measurement = c.noise || c.quantization ? section("measurement") : nullptr) {
    if (c.noise) {
      // 0 is no noise; a negative σ is left for the scenario's check to reject.
      (*measurement)["noise"] =
          *c.noise == 0.0 ? nlohmann::json{{"kind", "none"}} : nlohmann::json{{"kind", "gaussian"}, {"std", *c.noise}};
    }
    if (c.quantization && *c.quantization != 0.0) (*measurement)["quantization"] = {{"resolution", *c.quantization}};
    if (c.quantization && *c.quantization == 0.0) measurement->erase("quantization");
  }
  return doc;
}

void run_simulate_log(const SimulateLogCommand& c) {
  const SimulatedLog log = simulate_log(simulate_log_scenario(c), c.scenario, c.options);
  write_file_atomically(c.out, simulated_log_csv(log));
  std::printf("simulated %ld samples of %d joint(s) of %s (seed %llu); wrote %s\n", log.run.log.samples(),
              log.run.log.joints(), c.scenario.c_str(),
              static_cast<unsigned long long>(log.header["seed"].get<std::uint64_t>()), c.out.c_str());
}

}  // namespace

void add_identify_commands(CLI::App& app) {
  auto id = std::make_shared<IdentifyCommand>();
  CLI::App* identify_cmd = app.add_subcommand("identify", "fit friction from a logged run; print f+ and gains");
  identify_cmd->add_option("log", id->log_path, "the log (CSV: t, q, u [, qdot]; see docs/identification.md)")
      ->required();
  identify_cmd->add_option("--model", id->options.model, "coulomb_viscous, stribeck, or lugre_static (= stribeck)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, FrictionModel>{{"coulomb_viscous", FrictionModel::kCoulombViscous},
                                               {"stribeck", FrictionModel::kStribeck},
                                               {"lugre_static", FrictionModel::kStribeck}},
          CLI::ignore_case));
  identify_cmd->add_option("--out", id->out, "the identification file (JSON)")->capture_default_str();
  identify_cmd->add_option("--fit-csv", id->fit_csv_path, "the fit trace for the plot (default: <out>_fit.csv)");
  identify_cmd
      ->add_option("--fit-csv-rows", id->fit_csv_rows,
                   "at most this many rows in the fit trace, every k-th sample of a longer log (0: every "
                   "sample)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  identify_cmd->add_option("--inertia", id->options.inertia, "J: the known value, or the start when fitted")
      ->capture_default_str();
  identify_cmd->add_flag("--known-inertia", id->known_inertia, "hold J at --inertia instead of fitting it");
  identify_cmd->add_flag("--gravity", id->options.fit_gravity, "fit a gravity term G sin q");
  identify_cmd->add_flag("--offset", id->options.fit_offset, "fit a constant offset c");
  identify_cmd->add_option("--loss", id->options.loss, "robust loss: none, huber, cauchy")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, RobustLoss>{
              {"none", RobustLoss::kNone}, {"huber", RobustLoss::kHuber}, {"cauchy", RobustLoss::kCauchy}},
          CLI::ignore_case));
  identify_cmd->add_option("--k-sigma", id->options.k_sigma, "f+ margin in standard errors")->capture_default_str();
  identify_cmd->add_option("--velocity-range", id->options.velocity_range, "|qdot| range for f+ (0: the log's)")
      ->capture_default_str();
  identify_cmd->add_option("--q", id->options.q, "the q of condition (5)")->capture_default_str();
  identify_cmd->add_option("--segment-length", id->options.segment_length, "samples per shooting segment")
      ->capture_default_str();
  identify_cmd->add_flag("!--independent-segments", id->options.link_segments,
                         "no continuity between shooting segments: each starts from its own state (for a "
                         "closed-loop log, whose free simulation drifts)");
  identify_cmd->add_option("--substeps", id->options.substeps, "RK4 steps per sample in the cost")
      ->capture_default_str();
  identify_cmd->add_option("--smoother-half-width", id->options.smoother_half_width, "m of the 2m+1 smoother")
      ->capture_default_str();
  identify_cmd
      ->add_option("--reference-half-width", id->options.reference_half_width,
                   "m of the 2m+1 smoother of the reference acceleration f+ compares the model with")
      ->capture_default_str();
  identify_cmd->add_option("--stribeck-shape", id->options.stribeck_shape, "delta of the Stribeck law (fixed)")
      ->capture_default_str();
  identify_cmd->add_flag("!--no-simulation-error", id->options.simulation_error, "stop after the equation-error fit");
  identify_cmd->add_option("--position-scale", id->read.position_scale, "per joint, multiplies q (e.g. -1)");
  identify_cmd->add_option("--input-scale", id->read.input_scale, "per joint, multiplies u (e.g. -1)");
  identify_cmd->add_option("--threads", id->options.threads, "Ceres threads")->capture_default_str();
  identify_cmd->add_option("--max-iterations", id->options.max_iterations, "iterations per Ceres solve")
      ->capture_default_str();
  identify_cmd->add_flag("--accept-no-convergence", id->accept_no_convergence,
                         "exit 0 even if the estimate's solve stopped at --max-iterations");
  identify_cmd->add_flag("!--no-law-comparison", id->compare_laws,
                         "do not fit the other laws to compare them with the chosen one (BIC)");
  identify_cmd->callback([id] { run_identify(*id); });

  auto idim = std::make_shared<IdimCommand>();
  CLI::App* idim_cmd = app.add_subcommand(
      "idim", "fit J, viscous, Coulomb (and G, c) by inverse dynamics and least squares, the reference pipeline");
  idim_cmd->add_option("log", idim->log_path, "the log (CSV: t, q, u; see docs/identification.md)")->required();
  idim_cmd->add_option("--validate", idim->validation_logs, "logs the fit never saw: their relative force error");
  idim_cmd->add_option("--out", idim->out, "the result (JSON)")->capture_default_str();
  idim_cmd->add_flag("--gravity", idim->options.fit_gravity, "fit a gravity term G sin q");
  idim_cmd->add_flag("--offset", idim->options.fit_offset, "fit a constant offset c");
  idim_cmd->add_option("--cutoff", idim->options.cutoff, "the Butterworth low-pass's cutoff [Hz]")
      ->capture_default_str();
  idim_cmd->add_option("--filter-order", idim->options.filter_order, "its order (even)")->capture_default_str();
  idim_cmd->add_option("--edge", idim->options.edge_samples, "samples dropped at each end")->capture_default_str();
  idim_cmd->add_option("--decimation", idim->options.decimation, "keep every r-th row after low-passing (1: all)")
      ->capture_default_str();
  idim_cmd->add_option("--position-scale", idim->read.position_scale, "per joint, multiplies q (e.g. -1)");
  idim_cmd->add_option("--input-scale", idim->read.input_scale, "per joint, multiplies u (e.g. -1)");
  idim_cmd->callback([idim] { run_idim(*idim); });

  auto sim = std::make_shared<SimulateLogCommand>();
  CLI::App* sim_cmd = app.add_subcommand("simulate-log", "write the log of a simulated run of a scenario's plant");
  sim_cmd
      ->add_option("scenario", sim->scenario,
                   "a scenario file (docs/scenario.md), or a built-in: pendulum (the paper's), stribeck_joint")
      ->required();
  sim_cmd->add_option("--out", sim->out, "the log (CSV)")->capture_default_str();
  sim_cmd->add_option("--delta", sim->delta, "sampling interval [s] (replaces the scenario's)");
  sim_cmd->add_option("--duration", sim->duration, "[s] (replaces the scenario's)");
  sim_cmd->add_option("--noise", sim->noise,
                      "Gaussian position noise sigma [rad] (replaces measurement.noise; 0: none)");
  sim_cmd->add_option("--quantization", sim->quantization,
                      "position quantum [rad] (replaces measurement.quantization; 0: none)");
  sim_cmd->add_option("--outliers", sim->options.outlier_fraction, "share of samples with a spike")
      ->capture_default_str();
  sim_cmd->add_option("--outlier-size", sim->options.outlier_size, "spike [rad]")->capture_default_str();
  sim_cmd->add_option("--seed", sim->options.seed,
                      "the sensor's seed (default: that of the scenario's first replicate)");
  sim_cmd->add_flag("--with-velocity", sim->options.with_velocity, "log the true velocity as qdot");
  sim_cmd->callback([sim] { run_simulate_log(*sim); });
}

}  // namespace stobench
