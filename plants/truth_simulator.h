#pragma once
// The truth integrator: model (1) integrated much finer than the sample step, with exact
// stick-slip for set-valued dry friction.
//
// Each joint is in one of three modes: stuck (q̇_j = 0 held), or sliding in direction ±1.
// Within a mode the right-hand side is smooth (a sliding joint's dry friction is held at its
// direction), so classic RK4 keeps its fourth order. Mode changes are events:
//  - a sliding joint whose velocity reaches zero: the crossing time is located by bisection on
//    the RK4 step length; the joint then sticks if the friction force needed to hold it,
//    F_j = [τ − C q̇ − G − M q̈]_j with q̈_j = 0, is within its static level, and otherwise slides
//    on in the direction of F_j;
//  - a stuck joint whose holding force exceeds its static level breaks away in the direction of
//    that force (checked at every substep start).
// With joints stuck, the free joints' accelerations solve the inertia equations with the stuck
// rows and columns replaced by the identity (their accelerations are zero), which is exact for
// the coupled n-joint case. This is an event-driven stuck mode rather than Karnopp's band, so a
// body at rest under a force below the static level stays exactly at rest, with no chattering.
//
// A dynamic friction law (LuGre, kStates > 0) has no set-valued part: its force F(v, z) is smooth
// and sticking is the bristle's pre-sliding, so there are no events; the simulator instead
// carries the internal state z and integrates (q, q̇, z) with RK4. The bristle is stiff
// (∂ż/∂z = −σ0 |v| / g(v)), so each substep is cut into pieces with h |∂ż/∂z| <= kStiffStepLimit,
// re-evaluated at every piece: explicit RK4 then stays inside its stability region (|hλ| < 2.78
// on the real axis) with a margin that keeps its error on the bristle transient small; a test
// checks it against a ten-times finer run. This costs steps only while sliding fast, and keeps
// one integrator for every plant.
// A driven plant's drive d(t) is evaluated at each RK4 stage time.

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "stobench/estimators/parameter_checks.h"
#include "stobench/plants/mechanical_plant.h"

namespace stobench {

/// How finely the truth is integrated between two samples.
struct TruthIntegratorOptions {
  /// The most RK4 substeps of one sample interval (their count is an int; a max_substep that
  /// asks for more is refused, never truncated).
  static constexpr double kMaxSubsteps = 1e7;

  double max_substep = 1e-5;  ///< the RK4 step never exceeds this [s]
  int min_substeps = 4;       ///< at least this many RK4 steps per sample interval
  /// For dynamic friction: the largest h σ0 |v| / g(v) of one RK4 piece (stability limit 2.78).
  double stiff_step_limit = 0.5;

  void validate() const {
    require_positive(max_substep, "truth_integrator.max_substep");
    require(min_substeps >= 1, "truth_integrator.min_substeps must be >= 1, got " + std::to_string(min_substeps));
    require(std::isfinite(stiff_step_limit) && stiff_step_limit > 0.0 && stiff_step_limit <= 2.5,
            "truth_integrator.stiff_step_limit must be in (0, 2.5] (RK4 is unstable beyond 2.78), got " +
                describe_value(stiff_step_limit));
  }

  nlohmann::json describe() const {
    return {{"method", "rk4_event_driven_stick_slip"},
            {"max_substep", max_substep},
            {"min_substeps", min_substeps},
            {"stiff_step_limit", stiff_step_limit}};
  }
};

enum class JointMode { kStuck, kSlidingPositive, kSlidingNegative };

template <MechanicalPlant Plant>
class TruthSimulator {
 public:
  static constexpr int kDim = Plant::kDim;
  using V = Vec<kDim>;
  using Friction = FrictionOf<Plant>;
  static constexpr bool kDynamicFriction = DynamicFriction<Friction>;

  TruthSimulator(Plant plant, TruthIntegratorOptions options) : plant_(std::move(plant)), options_(options) {
    options_.validate();
  }

  /// Starts at time t0 in state (q0, q̇0). A joint at zero velocity starts stuck; it breaks away
  /// at the first substep if the input then applied exceeds what friction can hold.
  void reset(double t0, const V& q0, const V& qdot0) {
    require_finite(t0, "truth.t0");
    require_finite(q0, "truth.q0");
    require_finite(qdot0, "truth.qdot0");
    t_ = t0;
    q_ = q0;
    qdot_ = qdot0;
    z_.setZero();
    events_ = 0;
    for (int j = 0; j < kDim; ++j) {
      mode_[j] = qdot0[j] > 0   ? JointMode::kSlidingPositive
                 : qdot0[j] < 0 ? JointMode::kSlidingNegative
                                : JointMode::kStuck;
    }
  }

  /// Integrates over [t, t + dt) with the input u held constant (zero-order hold).
  void advance(double dt, const V& u) {
    require_positive(dt, "truth.advance dt");
    const double needed = std::ceil(dt / options_.max_substep);
    if (!(needed <= TruthIntegratorOptions::kMaxSubsteps)) {
      throw std::invalid_argument("truth.advance: an interval of " + describe_value(dt) + " s needs " +
                                  describe_value(needed) + " RK4 substeps of truth_integrator.max_substep = " +
                                  describe_value(options_.max_substep) + " s, more than 1e7; increase max_substep");
    }
    const int substeps = std::max(options_.min_substeps, static_cast<int>(needed));
    const double h = dt / substeps;
    const double t_end = t_ + dt;
    for (int i = 0; i < substeps; ++i) {
      if constexpr (kDynamicFriction) {
        integrate_dynamic_substep(h, u);
      } else {
        integrate_substep(h, u);
      }
    }
    t_ = t_end;  // no drift of the clock from summing substeps
  }

  double time() const { return t_; }
  const V& q() const { return q_; }
  const V& qdot() const { return qdot_; }
  JointMode mode(int j) const { return mode_[j]; }
  int events() const { return events_; }  ///< mode changes so far (static friction laws)
  /// The friction laws' internal states (LuGre: the bristle deflections z; zero for static laws).
  const V& friction_state() const { return z_; }
  /// The friction force of each joint now: F(v, z) for dynamic laws; for static laws the sliding
  /// force, and 0 for a stuck joint (its holding force depends on the input, see holding_force).
  V friction_force() const {
    V f;
    for (int j = 0; j < kDim; ++j) {
      if constexpr (kDynamicFriction) {
        f[j] = friction_of(plant_, j).force(qdot_[j], z_[j]);
      } else {
        f[j] =
            mode_[j] == JointMode::kStuck ? 0.0 : friction_of(plant_, j).sliding_force(qdot_[j], direction(mode_[j]));
      }
    }
    return f;
  }
  const Plant& plant() const { return plant_; }

  /// The acceleration in the current modes (stuck joints: zero); static friction laws.
  V acceleration(const V& u) const requires(!kDynamicFriction) { return acceleration(t_, q_, qdot_, u, mode_); }

 private:
  using Modes = std::array<JointMode, kDim>;

  static int direction(JointMode m) {
    return m == JointMode::kSlidingPositive ? 1 : m == JointMode::kSlidingNegative ? -1 : 0;
  }

  /// Generalized force without the friction of stuck joints: τ + d(t) − C q̇ − G − P_sliding.
  V applied_force(double t, const V& q, const V& qdot, const V& u, const Modes& modes) const {
    V f = u + drive_forces_of(plant_, t) - coriolis_forces(plant_, q, qdot) - plant_.gravity_forces(q);
    for (int j = 0; j < kDim; ++j) {
      if (modes[j] != JointMode::kStuck) f[j] -= friction_of(plant_, j).sliding_force(qdot[j], direction(modes[j]));
    }
    return f;
  }

  /// q̈ with stuck joints held: the inertia equations with stuck rows/columns set to identity.
  V acceleration(double t, const V& q, const V& qdot, const V& u, const Modes& modes) const {
    Mat<kDim> m = mass_matrix(plant_, q);
    V f = applied_force(t, q, qdot, u, modes);
    for (int j = 0; j < kDim; ++j) {
      if (modes[j] == JointMode::kStuck) {
        m.row(j).setZero();
        m.col(j).setZero();
        m(j, j) = 1.0;
        f[j] = 0.0;
      }
    }
    return solve_inertia<kDim>(m, f);
  }

  /// The friction force each stuck joint must supply to stay at rest.
  V holding_force(const V& u, const Modes& modes) const {
    const V qddot = acceleration(t_, q_, qdot_, u, modes);
    return applied_force(t_, q_, qdot_, u, modes) - mass_matrix(plant_, q_) * qddot;
  }

  void release_unholdable_joints(const V& u) {
    for (int j = 0; j < kDim; ++j) {
      if (mode_[j] != JointMode::kStuck) continue;
      const double f = holding_force(u, mode_)[j];
      if (std::abs(f) > friction_of(plant_, j).static_level()) {
        mode_[j] = f > 0 ? JointMode::kSlidingPositive : JointMode::kSlidingNegative;
        ++events_;
      }
    }
  }

  struct StateRate {
    V q, qdot;
  };

  StateRate rk4(const V& q, const V& qdot, const V& u, double h) const {
    const V a1 = acceleration(t_, q, qdot, u, mode_);
    const V v1 = qdot;
    const V v2 = qdot + 0.5 * h * a1;
    const V a2 = acceleration(t_ + 0.5 * h, q + 0.5 * h * v1, v2, u, mode_);
    const V v3 = qdot + 0.5 * h * a2;
    const V a3 = acceleration(t_ + 0.5 * h, q + 0.5 * h * v2, v3, u, mode_);
    const V v4 = qdot + h * a3;
    const V a4 = acceleration(t_ + h, q + h * v3, v4, u, mode_);
    return {q + (h / 6.0) * (v1 + 2.0 * v2 + 2.0 * v3 + v4), qdot + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)};
  }

  /// True when some sliding joint's velocity has reached or passed zero.
  bool velocity_reversed(const V& qdot) const {
    for (int j = 0; j < kDim; ++j) {
      const int d = direction(mode_[j]);
      if (d != 0 && d * qdot[j] <= 0.0) return true;
    }
    return false;
  }

  void integrate_substep(double h, const V& u) {
    double remaining = h;
    // Each pass either finishes the substep or stops at an event. A joint changes mode at most
    // a few times per substep under a held input; more means Zeno behaviour, reported, never
    // silently skipped.
    for (int pass = 0; remaining > 0.0; ++pass) {
      if (pass > 4 * kDim + 4) {
        throw std::runtime_error("truth integrator: too many stick-slip events within one substep of " +
                                 describe_value(h) + " s at t = " + describe_value(t_) +
                                 "; reduce truth_integrator.max_substep");
      }
      release_unholdable_joints(u);
      StateRate next = rk4(q_, qdot_, u, remaining);
      if (!velocity_reversed(next.qdot)) {
        q_ = next.q;
        qdot_ = next.qdot;
        t_ += remaining;
        return;
      }
      // Bisect for the first time a sliding velocity reaches zero.
      double lo = 0.0, hi = remaining;
      for (int it = 0; it < 60 && hi - lo > 1e-15; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (velocity_reversed(rk4(q_, qdot_, u, mid).qdot))
          hi = mid;
        else
          lo = mid;
      }
      next = rk4(q_, qdot_, u, hi);
      q_ = next.q;
      qdot_ = next.qdot;
      t_ += hi;
      remaining -= hi;
      stop_reversed_joints(u);
    }
  }

  /// At a velocity zero: the joints that reached it stop, then stick or slide on.
  void stop_reversed_joints(const V& u) {
    for (int j = 0; j < kDim; ++j) {
      const int d = direction(mode_[j]);
      if (d != 0 && d * qdot_[j] <= 0.0) {
        qdot_[j] = 0.0;
        mode_[j] = JointMode::kStuck;
        ++events_;
      }
    }
    release_unholdable_joints(u);
  }

  struct DynamicState {
    V q, qdot, z;
  };

  /// (q̇, q̈, ż) of model (1) with dynamic friction F_j(q̇_j, z_j).
  DynamicState dynamic_rate(double t, const DynamicState& x, const V& u) const {
    DynamicState rate{x.qdot, V(), V()};
    V f = u + drive_forces_of(plant_, t) - coriolis_forces(plant_, x.q, x.qdot) - plant_.gravity_forces(x.q);
    for (int j = 0; j < kDim; ++j) {
      rate.z[j] = friction_of(plant_, j).state_rate(x.qdot[j], x.z[j]);
      f[j] -= friction_of(plant_, j).force(x.qdot[j], x.z[j]);
    }
    rate.qdot = solve_inertia<kDim>(mass_matrix(plant_, x.q), f);
    return rate;
  }

  void integrate_dynamic_substep(double h, const V& u) {
    double remaining = h;
    while (remaining > 0.0) {
      double rate = 0.0;
      for (int j = 0; j < kDim; ++j) rate = std::max(rate, friction_of(plant_, j).stiffness_rate(qdot_[j]));
      if (!std::isfinite(rate)) {
        throw std::runtime_error("truth integrator: the friction state diverged at t = " + describe_value(t_));
      }
      const double piece = rate * remaining > options_.stiff_step_limit ? options_.stiff_step_limit / rate : remaining;
      const DynamicState x{q_, qdot_, z_};
      const auto at = [&](const DynamicState& k, double c) {
        return DynamicState{x.q + c * k.q, x.qdot + c * k.qdot, x.z + c * k.z};
      };
      const DynamicState k1 = dynamic_rate(t_, x, u);
      const DynamicState k2 = dynamic_rate(t_ + 0.5 * piece, at(k1, 0.5 * piece), u);
      const DynamicState k3 = dynamic_rate(t_ + 0.5 * piece, at(k2, 0.5 * piece), u);
      const DynamicState k4 = dynamic_rate(t_ + piece, at(k3, piece), u);
      const double w = piece / 6.0;
      q_ += w * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
      qdot_ += w * (k1.qdot + 2.0 * k2.qdot + 2.0 * k3.qdot + k4.qdot);
      z_ += w * (k1.z + 2.0 * k2.z + 2.0 * k3.z + k4.z);
      t_ += piece;
      remaining -= piece;
    }
    for (int j = 0; j < kDim; ++j) {
      mode_[j] = qdot_[j] > 0   ? JointMode::kSlidingPositive
                 : qdot_[j] < 0 ? JointMode::kSlidingNegative
                                : JointMode::kStuck;
    }
  }

  Plant plant_;
  TruthIntegratorOptions options_;
  double t_ = 0.0;
  V q_ = V::Zero();
  V qdot_ = V::Zero();
  V z_ = V::Zero();
  Modes mode_{};
  int events_ = 0;
};

}  // namespace stobench
