#pragma once
// A sampled cascade of a proportional position loop and a proportional velocity loop, the drive of
// the EMPS benchmark (Janot, Gautier and Brunot, "Data Set and Reference Models of EMPS", 2019,
// eq. 6–7). Every period T it reads the measured position q_m(k) and the reference q_g(k) and
// computes the voltage
//   q_fm(k) = 0.5 q_m(k) + 0.5 q_m(k−1)                 the two-tap position filter
//   q̇_m(k)  = (q_fm(k) − q_fm(k−1)) / T                  the backward difference of the filtered position
//   v(k)    = kp kv (q_g(k) − q_m(k)) − kv q̇_m(k) + w(k)  w: a voltage injected at the output (0 without)
//   vir(k)  = v(k) clipped to [−limit, limit]
// and the force gtau vir(k), held until the next sample. The drive has a state (q_m(k−1), q_fm(k−1)):
// reset(q0, v0) starts it as if the position had moved at the constant velocity v0 before, so that
// the first velocity it computes is v0 (v0 = 0: at rest). step() allocates nothing.

#include <algorithm>
#include <nlohmann/json.hpp>

#include "stobench/estimators/parameter_checks.h"

namespace stobench {

struct CascadedPositionDrive {
  double position_gain = 0.0;   ///< kp [1/s]
  double velocity_gain = 0.0;   ///< kv [V/(m/s)] (or per rad/s)
  double force_per_volt = 0.0;  ///< gtau [N/V]: the force is gtau vir
  double voltage_limit = 0.0;   ///< |vir| <= limit [V]
  double period = 0.0;          ///< T [s]

  void validate() const {
    require_positive(position_gain, "drive.kp");
    require_positive(velocity_gain, "drive.kv");
    require_positive(force_per_volt, "drive.gtau");
    require_positive(voltage_limit, "drive.voltage_limit");
    require_positive(period, "drive.period");
  }

  nlohmann::json describe() const {
    return {{"controller", "cascaded_position_drive"},
            {"kp", position_gain},
            {"kv", velocity_gain},
            {"gtau", force_per_volt},
            {"voltage_limit", voltage_limit},
            {"period", period},
            {"position_filter", "0.5 qm(k) + 0.5 qm(k-1)"},
            {"velocity", "backward difference of the filtered position"}};
  }
};

/// The drive's state and its step.
class CascadedPositionDriveLoop {
 public:
  explicit CascadedPositionDriveLoop(const CascadedPositionDrive& drive) : drive_(drive) { drive_.validate(); }

  /// Starts the filter as if q had moved at the constant velocity v0 up to q0: q_m(−1) = q0 − v0 T,
  /// q_fm(−1) = q0 − 1.5 v0 T, so that the first step's velocity is v0 when it measures q0.
  void reset(double q0, double v0) {
    require_finite(q0, "drive.q0");
    require_finite(v0, "drive.v0");
    previous_measured_ = q0 - v0 * drive_.period;
    previous_filtered_ = q0 - 1.5 * v0 * drive_.period;
    velocity_ = v0;
  }

  /// The saturated voltage vir(k) from the reference, the measured position and an injected voltage.
  double step(double reference, double measured, double injected = 0.0) noexcept {
    const double filtered = 0.5 * measured + 0.5 * previous_measured_;
    velocity_ = (filtered - previous_filtered_) / drive_.period;
    previous_measured_ = measured;
    previous_filtered_ = filtered;
    const double v = drive_.position_gain * drive_.velocity_gain * (reference - measured) -
                     drive_.velocity_gain * velocity_ + injected;
    return std::clamp(v, -drive_.voltage_limit, drive_.voltage_limit);
  }

  double force(double voltage) const noexcept { return drive_.force_per_volt * voltage; }
  /// q̇_m of the last step.
  double velocity() const noexcept { return velocity_; }
  const CascadedPositionDrive& drive() const noexcept { return drive_; }

 private:
  CascadedPositionDrive drive_;
  double previous_measured_ = 0.0;
  double previous_filtered_ = 0.0;
  double velocity_ = 0.0;
};

}  // namespace stobench
