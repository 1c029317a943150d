# Sourced by consumer_test.sh: the log a consumer observes and the bench's estimates on it.
# make_reference LOG REFERENCE: simulate tests/consumer/pendulum_log.json's run into LOG (CSV: t, q,
# u), then run the bench's super-twisting observer on it (`stobench estimate`, built as `run`
# builds it) and keep its trace (t, q_hat, qdot_hat, ...) in REFERENCE. MODEL_ARGS: the same
# model and gains for observe_log (inertia, viscous, the gravity coefficient 0.5 M g L, offset,
# alpha, lambda, delta).
make_reference() {
  local log=$1 reference=$2 stobench="$build/bench/stobench" scenario="$repo/tests/consumer/pendulum_log.json"
  local out
  out=$(dirname "$reference")/estimate
  "$stobench" simulate-log "$scenario" --out "$log" >/dev/null || fail "simulate-log"
  "$stobench" estimate "$log" --scenario "$scenario" --estimators super_twisting --reference none --stride 1 \
    --out "$out" >/dev/null || fail "stobench estimate"
  cp "$out/super_twisting_trace.csv" "$reference"
  local gravity_coefficient
  gravity_coefficient=$(/usr/bin/python3 -c 'print(repr(0.5 * 0.2 * 9.81 * 0.3))')
  MODEL_ARGS=(0.05 0.2 "$gravity_coefficient" 0 20 17 1e-4)
}
