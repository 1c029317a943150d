// The EKF floor's coordinates as lanes (bench/timing/step_floor_ekf.h), as the replicate-batching
// benchmark steps K Monte Carlo replicates together: each lane computes what the one-coordinate
// floor computes on that lane's samples alone, bit for bit, and a lane's numbers do not depend on
// the other lanes (nor on K).

#include <gtest/gtest.h>

#include <vector>

#include "bench/timing/benchmark_inputs.h"
#include "bench/timing/step_cost_estimators.h"

namespace stobench {
namespace {

constexpr int kLanes = 4;
constexpr int kSteps = 4000;

/// Lane r's samples: the paper's window with its own measurement offsets (up to r · 1e-4 rad,
/// varying with k) and input offset r · 0.01 N m, so a lane reading another lane's y or u is
/// caught; and its own start, q shifted by r · 1e-3 rad.
Sample<1> lane_sample(const Sample<1>& s, int r, int k) {
  Sample<1> out = s;
  out.y[0] += 1e-4 * r * (static_cast<double>(k % 7) - 3.0) / 3.0;
  out.u[0] += 0.01 * r;
  return out;
}

Estimate<1> lane_start(const Estimate<1>& x0, int r) {
  Estimate<1> out = x0;
  out.q[0] += 1e-3 * r;
  return out;
}

Sample<kLanes> batched_sample(const Sample<1>& s, int k) {
  Sample<kLanes> out;
  out.t = s.t;
  for (int r = 0; r < kLanes; ++r) {
    const Sample<1> lane = lane_sample(s, r, k);
    out.y[r] = lane.y[0];
    out.u[r] = lane.u[0];
  }
  return out;
}

// Vectorized or not, a lane does the same IEEE operations (the build has no -ffast-math and
// contracts nothing), so K lanes are K one-lane runs bit for bit.
TEST(ReplicateBatchEkf, FourLanesAreFourOneLaneRunsBitForBit) {
  const StepWindow<1>& window = paper_step_window<1>();
  EkfFloor<kLanes> batch = make_ekf_floor<kLanes>();
  Estimate<kLanes> start;
  for (int r = 0; r < kLanes; ++r) {
    start.q[r] = lane_start(window.x0, r).q[0];
    start.qdot[r] = window.x0.qdot[0];
  }
  batch.reset(start);
  std::vector<Estimate<kLanes>> batched(kSteps);
  for (int k = 0; k < kSteps; ++k) {
    batch.step(batched_sample(window.samples[k], k));
    for (int r = 0; r < kLanes; ++r) {
      batched[k].q[r] = batch.q(r);
      batched[k].qdot[r] = batch.qdot(r);
    }
  }
  for (int r = 0; r < kLanes; ++r) {
    EkfFloor<1> one = make_ekf_floor<1>();
    one.reset(lane_start(window.x0, r));
    for (int k = 0; k < kSteps; ++k) {
      one.step(lane_sample(window.samples[k], r, k));
      ASSERT_EQ(batched[k].q[r], one.q(0)) << "step " << k << " lane " << r;
      ASSERT_EQ(batched[k].qdot[r], one.qdot(0)) << "step " << k << " lane " << r;
    }
  }
}

}  // namespace
}  // namespace stobench
