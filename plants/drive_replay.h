#pragma once
// A one-joint plant in closed loop with a cascaded position drive (cascaded_position_drive.h) that
// tracks a recorded reference: the forward simulation of a logged closed loop, as the EMPS benchmark
// validates its model (Janot, Gautier and Brunot 2019). The sampling loop of sampled_run.h runs it:
// at each sample t_k = k T the drive measures the truth's position (an exact sensor), computes
// vir_k from the reference sample k and the injected voltage of sample k, and the truth simulator
// integrates the plant under the force gtau vir_k held over [t_k, t_{k+1}). The dry friction's sign
// at zero velocity is the truth simulator's set-valued one (a joint stops and sticks while the force
// it needs to stay at rest is within its static level), integrated by RK4 between the events.

#include <stdexcept>
#include <string>
#include <vector>

#include "stobench/plants/cascaded_position_drive.h"
#include "stobench/plants/sampled_run.h"

namespace stobench {

/// Simulates the loop over the samples of reference (at least 2), from the plant's state x0 and the
/// drive reset to x0 (CascadedPositionDriveLoop::reset); injected is empty (none) or one voltage per
/// sample. The run's samples hold t_k, the position the drive measured and the force gtau vir_k, its
/// truth q and q̇ at t_k. Throws std::invalid_argument for inputs of the wrong size.
template <MechanicalPlant Plant>
SampledRun<1> replay_drive(const Plant& plant, const CascadedPositionDrive& drive, const std::vector<double>& reference,
                           const std::vector<double>& injected, const Estimate<1>& x0,
                           const TruthIntegratorOptions& truth = {}) {
  static_assert(Plant::kDim == 1, "the drive has one axis");
  require(reference.size() >= 2,
          "drive replay: the reference has " + std::to_string(reference.size()) + " samples; at least 2 are needed");
  require(injected.empty() || injected.size() == reference.size(),
          "drive replay: " + std::to_string(injected.size()) + " injected voltages for " +
              std::to_string(reference.size()) + " reference samples");
  CascadedPositionDriveLoop loop(drive);
  loop.reset(x0.q[0], x0.qdot[0]);
  SamplingOptions sampling{
      .delta = drive.period, .duration = static_cast<double>(reference.size() - 1) * drive.period, .truth = truth};
  std::size_t k = 0;
  Estimate<1> measured;
  return detail::sample_closed_loop(
      plant,
      [&](double, const Vec<1>& q, const Vec<1>&) {
        const double vir = loop.step(reference[k], q[0], injected.empty() ? 0.0 : injected[k]);
        ++k;
        return Vec<1>(loop.force(vir));
      },
      x0, sampling,
      [&](double, const Vec<1>& y, const Estimate<1>& x) -> const Estimate<1>& {
        measured = {y, x.qdot};
        return measured;
      },
      [](const Vec<1>&) {}, StopRequest{});
}

}  // namespace stobench
