#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite; non-zero on any failure.
# What CI runs (.ci/run), in three stages:
#   1. the Release build and every test (ctest);
#   2. the same tests built with AddressSanitizer + UndefinedBehaviorSanitizer (build-sanitize/),
#      but one slow Monte Carlo test (SANITIZE_EXCLUDE below);
#   3. each libFuzzer target (tests/fuzz, built with clang in build-fuzz/) for
#      STOBENCH_FUZZ_SECONDS seconds (default 30) from its seed corpus.
# Usage: scripts/test.sh [--quick]      (--quick: stage 1 only)
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=0
for arg in "$@"; do
  case "$arg" in
    --quick) quick=1 ;;
    *) echo "scripts/test.sh: unknown argument '$arg' (known: --quick)" >&2; exit 2 ;;
  esac
done
fuzz_seconds="${STOBENCH_FUZZ_SECONDS:-30}"
log_dir="$(mktemp -d)"
trap 'rm -rf "$log_dir"' EXIT

passed=0
failed=0
# Runs ctest in a build directory and adds its counts to the totals.
run_ctest() {
  local build_dir="$1" name="$2" status=0
  shift 2
  ctest --test-dir "$build_dir" --output-on-failure --parallel "$(nproc)" "$@" 2>&1 | tee "$log_dir/$name.log" || status=$?
  local line
  line="$(grep -E '[0-9]+% tests passed, [0-9]+ tests failed out of [0-9]+' "$log_dir/$name.log" | tail -1)"
  if [ -z "$line" ]; then
    echo "scripts/test.sh: ctest ($name) ran no test" >&2
    failed=$((failed + 1))
    return
  fi
  local total fails
  fails="$(sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\1/' <<<"$line")"
  total="$(sed -E 's/.* ([0-9]+) tests failed out of ([0-9]+).*/\2/' <<<"$line")"
  passed=$((passed + total - fails))
  failed=$((failed + fails))
  if [ "$status" -ne 0 ] && [ "$fails" -eq 0 ]; then failed=$((failed + 1)); fi
}

bash "$repo/scripts/build.sh" "$repo/build"
run_ctest "$repo/build" release

# Slow under the sanitizers (about 130 s: 50 Monte Carlo identifications): it runs in stage 1,
# and the faster identification tests run its code under the sanitizers.
SANITIZE_EXCLUDE='NoisyLogs'

if [ "$quick" -eq 0 ]; then
  echo "== sanitizers: ASan + UBSan build of the suite"
  bash "$repo/scripts/build.sh" "$repo/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTOBENCH_SANITIZE=ON \
    -DSTOBENCH_BUILD_BENCHMARKS=OFF
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    run_ctest "$repo/build-sanitize" sanitize -E "$SANITIZE_EXCLUDE"

  echo "== fuzzing: each target for ${fuzz_seconds} s"
  bash "$repo/scripts/build.sh" "$repo/build-fuzz" -DCMAKE_CXX_COMPILER=clang++ -DSTOBENCH_FUZZ=ON \
    -DSTOBENCH_BUILD_TESTS=OFF -DSTOBENCH_BUILD_BENCHMARKS=OFF -- scenario_fuzzer table_fuzzer log_csv_fuzzer
  for corpus in "$repo"/tests/fuzz/corpus/*/; do
    target="$(basename "$corpus")_fuzzer"
    work="$log_dir/corpus-$target"
    artifacts="$repo/build-fuzz/artifacts"  # kept: a crashing input is the regression test to write
    mkdir -p "$work" "$artifacts"
    cp "$corpus"/* "$work"/
    if "$repo/build-fuzz/tests/fuzz/$target" "$work" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 \
         -artifact_prefix="$artifacts/$target-" -print_final_stats=1 >"$log_dir/$target.log" 2>&1; then
      echo "fuzz: $target ran ${fuzz_seconds} s with no crash ($(grep -m1 -Eo 'stat::number_of_executed_units: *[0-9]+' "$log_dir/$target.log" | grep -Eo '[0-9]+') inputs)"
      passed=$((passed + 1))
    else
      echo "fuzz: $target FAILED; its log:" >&2
      tail -50 "$log_dir/$target.log" >&2
      echo "fuzz: the inputs that failed are kept in $artifacts:" >&2
      ls "$artifacts" >&2 || true
      failed=$((failed + 1))
    fi
  done
fi

echo "tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
