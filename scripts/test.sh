#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite; non-zero on any failure.
# What CI runs (.ci/run), in stages, each printing its time:
#   install    the missing Debian packages (scripts/install_deps.sh);
#   format     every C++ file formatted as .clang-format says (scripts/check_format.sh);
#   release    the Release build (g++, the flags of the published numbers) and every test (ctest),
#              the include-direction test among them;
#   consumer   the library as a user's project links it: against an installed prefix, with
#              add_subdirectory and from the Debian package (tests/consumer/consumer_test.sh);
#   cluster    a study submitted with `stobench slurm` to a real, local one-node Slurm, its merged
#              table checked against a single-machine run (tests/cluster/slurm_study_test.sh);
#   sanitize   one clang build with AddressSanitizer + UndefinedBehaviorSanitizer and the fuzzers'
#              coverage instrumentation in the sources the fuzzers feed (build-sanitize/): the
#              same tests but the slowest identifications, two tuner searches, one study table and
#              the Python figure test (SANITIZE_EXCLUDE below, with why), then each libFuzzer
#              target of tests/fuzz, one per core at a time, for STOBENCH_FUZZ_SECONDS seconds
#              (default 20) from its seed
#              corpus (tests/fuzz/corpus/NAME/), with its dictionary of JSON keys if it has one
#              (tests/fuzz/NAME.dict), inputs up to 1 MB, and libFuzzer's seed STOBENCH_FUZZ_SEED
#              (default 1).
# Usage: scripts/test.sh [--quick]      (--quick: install, format and release only)
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
quick=0
for arg in "$@"; do
  case "$arg" in
    --quick) quick=1 ;;
    *) echo "scripts/test.sh: unknown argument '$arg' (known: --quick)" >&2; exit 2 ;;
  esac
done
fuzz_seconds="${STOBENCH_FUZZ_SECONDS:-20}"
# libFuzzer's seed: fixed, so a run explores the same inputs first and a failure can be rerun.
fuzz_seed="${STOBENCH_FUZZ_SEED:-1}"
log_dir="$(mktemp -d)"
trap 'rm -rf "$log_dir"' EXIT

passed=0
failed=0
skipped=0
stage_times=()
stage_start=0
begin_stage() {
  stage_name="$1"
  stage_start="$(date +%s)"
  echo "== stage $stage_name: $2"
}
end_stage() {
  local seconds=$(($(date +%s) - stage_start))
  stage_times+=("$stage_name $((seconds / 60)) min $((seconds % 60)) s")
  echo "== stage $stage_name took $((seconds / 60)) min $((seconds % 60)) s"
}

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
  # ctest counts a skipped test (exit 77: data not on this machine) among the passed ones.
  local skips
  skips="$(grep -c -E '\*\*\*Skipped' "$log_dir/$name.log" || true)"
  passed=$((passed + total - fails - skips))
  skipped=$((skipped + skips))
  failed=$((failed + fails))
  if [ "$status" -ne 0 ] && [ "$fails" -eq 0 ]; then failed=$((failed + 1)); fi
}

begin_stage install "the Debian packages stobench needs"
bash "$repo/scripts/install_deps.sh"
end_stage

begin_stage format "clang-format check"
if bash "$repo/scripts/check_format.sh"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
end_stage

begin_stage release "Release build (g++) and the whole suite"
bash "$repo/scripts/build.sh" "$repo/build"
run_ctest "$repo/build" release
end_stage

# A stage that is one test script, counted as one test: run_script_stage NAME DESCRIPTION SCRIPT ARGS...
run_script_stage() {
  begin_stage "$1" "$2"
  if bash "${@:3}"; then passed=$((passed + 1)); else failed=$((failed + 1)); fi
  end_stage
}

if [ "$quick" -eq 0 ]; then
  run_script_stage consumer "a user's project against the installed library, add_subdirectory and the .deb" \
    "$repo/tests/consumer/consumer_test.sh" "$repo/build"
  run_script_stage cluster "a study as a Slurm job array on a local one-node Slurm" \
    "$repo/tests/cluster/slurm_study_test.sh" "$repo/build/bench/stobench"
fi

# Slow under the sanitizers, and run in the release stage: the times are CPU seconds under ASan at
# -O1 on the 2-core machine. The EMPS benchmark's identification on its 24 841 samples (285 s); the
# model-mismatch file's stiff LuGre truths and repeated identifications (ModelMismatch, 130 s;
# ModelAdequacy, 26 s; Restarts, 62 s); the gain tuner's exhaustive search and its two-thread rerun
# (47 s); the noise-sensitivity study's published table (30 s). The code they run is run under the
# sanitizers by the faster tests of the same units: the log reader and `identify` on simulated logs,
# the other identification tests, the tuner's held-out tests, the two other published tables. The
# figure test is Python only: the sanitizers have nothing to check in it.
SANITIZE_EXCLUDE='EmpsDataset|NoisyLogs|ModelMismatch|ModelAdequacy|Restarts|Figures'
SANITIZE_EXCLUDE+='|GainTuner.FindsTheBestLambdaOfAnExhaustiveSearch|GainTuner.IsDeterministicForASeedWhateverTheThreads'
SANITIZE_EXCLUDE+='|PublishedTable.AFreshRunGivesTheCommittedRows/"noise_sensitivity"'

if [ "$quick" -eq 0 ]; then
  begin_stage sanitize "one clang build with ASan + UBSan for the suite and the fuzzers"
  bash "$repo/scripts/build.sh" "$repo/build-sanitize" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug \
    -DSTOBENCH_SANITIZE=ON -DSTOBENCH_FUZZ=ON -DSTOBENCH_BUILD_BENCHMARKS=OFF
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    run_ctest "$repo/build-sanitize" sanitize -E "$SANITIZE_EXCLUDE"

  # One fuzzer per core at a time; each writes its exit status beside its log.
  echo "== fuzzing: each target for ${fuzz_seconds} s, $(nproc) at a time"
  artifacts="$repo/build-sanitize/artifacts"  # kept: a crashing input is the regression test to write
  mkdir -p "$artifacts"
  fuzz() {
    local name="$1" target="$1_fuzzer" work="$log_dir/corpus-$1_fuzzer" status=0
    mkdir -p "$work"
    cp "$repo/tests/fuzz/corpus/$name"/* "$work"/
    local dict=()
    if [ -f "$repo/tests/fuzz/$name.dict" ]; then dict=(-dict="$repo/tests/fuzz/$name.dict"); fi
    "$repo/build-sanitize/tests/fuzz/$target" "$work" -max_total_time="$fuzz_seconds" -seed="$fuzz_seed" -timeout=10 \
      -rss_limit_mb=2048 -max_len=1048576 "${dict[@]}" -artifact_prefix="$artifacts/$target-" -print_final_stats=1 \
      >"$log_dir/$target.log" 2>&1 || status=$?
    echo "$status" >"$log_dir/$target.status"
  }
  fuzz_names=()
  for corpus in "$repo"/tests/fuzz/corpus/*/; do
    fuzz_names+=("$(basename "$corpus")")
    fuzz "${fuzz_names[-1]}" &
    if [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; then wait -n || true; fi
  done
  wait
  for name in "${fuzz_names[@]}"; do
    target="${name}_fuzzer"
    if [ "$(cat "$log_dir/$target.status")" = 0 ]; then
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
  end_stage
fi

echo "== stage times"
printf '  %s\n' "${stage_times[@]}"
echo "tests: $passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
