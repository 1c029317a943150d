#pragma once
// A logged closed loop replayed by simulation (`stobench replay LOG.csv`, docs/identification.md):
// the log's reference position qg drives the cascaded position drive of plants/cascaded_position_drive.h
// around the identified joint M q̈ + Fv q̇ + Fc sign(q̇) + c = gtau vir (plants/drive_replay.h), and the
// simulated position and velocity are compared with the measured ones, as the EMPS benchmark validates
// its model (Janot, Gautier and Brunot 2019: relative errors of 0.014 % in position and 0.23 % in velocity).
//
// The log: t, q, u and the reference column qg (the loop's set point, in SI by its unit); an optional
// column pulses, a voltage added to the drive's output at each sample (the EMPS cross-test's pulses:
// the logged vir exceeds the drive's output from the logged positions by 5.07 V while one is on); and,
// in its leading '#' comment, a JSON object with the drive's gains: kp_per_s, kv_V_s_per_m,
// gtau_N_per_V and vir_limit_V, as bench/datasets/emps.py writes them. The drive's period is the
// log's median step.
//
// Choices, each in the summary: the plant starts at the log's first position with the reference
// velocity's first value, the drive's filter as if it had moved at that velocity before
// (CascadedPositionDriveLoop::reset); the drive measures the simulated position exactly (no encoder
// quantization); the truth simulator integrates with its default substeps and its set-valued sign.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "identification/log_csv.h"
#include "stobench/plants/cascaded_position_drive.h"
#include "stobench/plants/drive_replay.h"

namespace stobench {

struct ClosedLoopLog {
  MotionLog log{};
  CascadedPositionDrive drive{};
  std::vector<double> reference{};         ///< qg_k
  std::vector<double> injected_voltage{};  ///< the pulses column; empty when the log has none
};

/// Reads a closed-loop log; a missing column, comment or gain is a std::invalid_argument naming the
/// file (and the JSON path of the gain) and what to give.
ClosedLoopLog read_closed_loop_log(const std::string& path);

/// The joint a replay simulates: M q̈ + Fv q̇ + Fc sign(q̇) + c = u.
struct ReplayModel {
  std::string label{};
  std::string source{};  ///< where the values come from (a file, or "--parameters")
  double inertia = 0.0, viscous = 0.0, coulomb = 0.0, offset = 0.0;
};

struct ClosedLoopReplay {
  ReplayModel model;
  std::vector<double> q{}, qdot{};       ///< the simulated position and velocity at each sample
  std::vector<double> force{};           ///< the drive's force gtau vir at each sample
  double position_relative_error = 0.0;  ///< ‖q_m − q̂‖ / ‖q_m‖ over every sample
  double velocity_relative_error = 0.0;  ///< ‖v − q̂̇‖ / ‖v‖, v the reference velocity
  double force_relative_error = 0.0;     ///< ‖u − û‖ / ‖u‖, u the logged force
};

/// ‖a − b‖ / ‖a‖ (Euclidean norms over the samples).
double relative_error(const std::vector<double>& a, const std::vector<double>& b);

/// The drive's force computed from the logged positions and reference (open loop, the drive reset at
/// rest at the first position), against the logged force: how well the drive's equations and gains
/// are the machine's. Samples from `skip` on (the drive's state before the log is unknown).
double drive_relative_error(const ClosedLoopLog& log, std::size_t skip);

/// Simulates the loop for one model; reference_velocity is the measured velocity v (one per sample).
ClosedLoopReplay replay_closed_loop(const ClosedLoopLog& log, const ReplayModel& model,
                                    const std::vector<double>& reference_velocity);

/// The choices of replay_closed_loop, for the summary.
nlohmann::json replay_choices();

}  // namespace stobench
