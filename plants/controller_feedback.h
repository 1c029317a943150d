#pragma once
// What a controller is fed: the true state, or an estimator's estimate (plants/sampled_run.h runs
// both). The paper designs controller and observer apart (Remark 1) and feeds the true state.

namespace stobench {

enum class ControllerFeedback { kTrueState, kEstimate };

}  // namespace stobench
