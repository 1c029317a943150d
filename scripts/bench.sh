#!/usr/bin/env bash
# The long benchmarks, which demo.sh does not run (docs/benchmarks.md), to results/bench/:
#  1. stobench_benchmarks: the step cost of every estimator against its hand-written floor, the
#     whole simulation against a floor loop with the same plant, a study cell against the sum of its
#     estimators' step costs and its truth, and the friction fit per logged sample; REPETITIONS
#     repetitions (default 5, at least 3) of each, interleaved in one shuffled order, every
#     repetition kept, to step_cost.json;
#  2. the Monte Carlo study bench/scenarios/monte_carlo_throughput.json (SEEDS seeds, default
#     1000) with `stobench run --threads 2`, STUDY_RUNS times (default 3), timed, to
#     monte_carlo_throughput.json;
#  3. `stobench identify` (Stribeck, without the law comparison) on a log of 50 s and one of
#     LONG_LOG_SECONDS (default 1000: a million samples at 1 ms) of the stribeck_joint block, their
#     peak memory and time, to long_log_identification.json;
# and renders them with `stobench bench-report` to step_cost.md.
# Usage: scripts/bench.sh [build-dir]. Takes about 11 minutes on 2 idle cores (after the build);
# on a shared machine, run it when the load is low (the files record the load average).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$(realpath -m "${1:-$repo/build}")"
repetitions="${REPETITIONS:-5}"
seeds="${SEEDS:-1000}"
study_runs="${STUDY_RUNS:-3}"
long_log_seconds="${LONG_LOG_SECONDS:-1000}"
short_log_seconds=50
if ! [[ "$repetitions" =~ ^[0-9]+$ ]] || ((repetitions < 3)); then
  echo "bench.sh: REPETITIONS=$repetitions: a published ratio is the median of at least 3 repetitions" >&2
  exit 2
fi
if ! [[ "$long_log_seconds" =~ ^[0-9]+$ ]] || ((long_log_seconds <= short_log_seconds)); then
  echo "bench.sh: LONG_LOG_SECONDS=$long_log_seconds: a whole number of seconds above the short log's $short_log_seconds" >&2
  exit 2
fi
# Relative paths, so the rendered report names its inputs as they are in the repository.
cd "$repo"
out="results/bench"
mkdir -p "$out"
stobench="$build_dir/bench/stobench"
commit="$(git -C "$repo" rev-parse HEAD)"
load() { cut -d' ' -f1-3 /proc/loadavg; }

bash "$repo/scripts/install_deps.sh"
cmake -S "$repo" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DSTOBENCH_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build_dir" --target stobench stobench_benchmarks --parallel "$(nproc)"

# Every repetition in the file (the report pairs a row's r-th repetition with its floor's r-th);
# the terminal shows the aggregates only.
"$build_dir/bench/stobench_benchmarks" --benchmark_repetitions="$repetitions" \
  --benchmark_enable_random_interleaving=true --benchmark_display_aggregates_only=true \
  --benchmark_out="$out/step_cost.json" --benchmark_out_format=json

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# The study runs in a fresh directory each time: an existing one would be resumed, not run.
scenario="$work/monte_carlo_throughput.json"
/usr/bin/python3 - "$repo/bench/scenarios/monte_carlo_throughput.json" "$scenario" "$seeds" <<'PY'
import json, sys
scenario = json.load(open(sys.argv[1]))
scenario["seeds"]["count"] = int(sys.argv[3])
json.dump(scenario, open(sys.argv[2], "w"), indent=1)
PY
: >"$work/study_runs"
for ((run = 1; run <= study_runs; ++run)); do
  before="$(load)"
  start="$(date +%s.%N)"
  # CPU time too: on a shared machine the wall time also counts the other users' load.
  /usr/bin/time -f "%U %S" -o "$work/cpu" "$stobench" run "$scenario" --threads 2 --out "$work/study_$run"
  end="$(date +%s.%N)"
  echo "$start $end $(cat "$work/cpu")|$before|$(load)" >>"$work/study_runs"
  rm -rf "$work/study_$run"
done
/usr/bin/python3 - "$out/monte_carlo_throughput.json" "$seeds" "$commit" "$work/study_runs" <<'PY'
import json, sys
path, seeds, commit, runs_file = sys.argv[1:]
runs = []
for line in open(runs_file):
    times, before, after = line.strip().split("|")
    start, end, user, system = (float(x) for x in times.split())
    runs.append({"wall_seconds": round(end - start, 2), "cpu_seconds": round(user + system, 2),
                 "load_average_before": before, "load_average_after": after})
json.dump({"scenario": "bench/scenarios/monte_carlo_throughput.json", "seeds": int(seeds), "threads": 2,
           "runs": runs, "git_commit": commit}, open(path, "w"), indent=1)
for r in runs:
    print(f"Monte Carlo study: {seeds} seeds in {r['wall_seconds']:.1f} s on 2 threads ({r['cpu_seconds']:.1f} s of CPU)")
PY

# The long log: the stribeck_joint block of Identification/stribeck_fit_seconds (1 ms sampling,
# 1e-4 rad of noise), identified as the benchmark does; the peak resident set from the kernel.
before="$(load)"
: >"$work/long_log_runs"
for seconds in "$short_log_seconds" "$long_log_seconds"; do
  "$stobench" simulate-log stribeck_joint --delta 1e-3 --duration "$seconds" --noise 1e-4 --out "$work/log.csv" >/dev/null
  /usr/bin/time -f "%M %e %U %S" -o "$work/identify_time" "$stobench" identify "$work/log.csv" --model stribeck \
    --no-law-comparison --out "$work/identification.json" >/dev/null
  logged="$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["log"]["samples"])' "$work/identification.json")"
  echo "$logged $(cat "$work/identify_time")" >>"$work/long_log_runs"
done
/usr/bin/python3 - "$out/long_log_identification.json" "$commit" "$before" "$(load)" "$work/long_log_runs" <<'PY'
import json, sys
path, commit, before, after, runs_file = sys.argv[1:]
logs = []
for line in open(runs_file):
    samples, peak_kib, wall, user, system = line.split()
    logs.append({"samples": int(samples), "peak_rss_kib": int(peak_kib), "wall_seconds": float(wall),
                 "cpu_seconds": round(float(user) + float(system), 2)})
json.dump({"command": "stobench identify LOG --model stribeck --no-law-comparison", "law": "stribeck",
           "logs": logs, "load_average_before": before, "load_average_after": after, "git_commit": commit},
          open(path, "w"), indent=1)
for l in logs:
    print(f"identify: {l['samples']} samples, peak {l['peak_rss_kib'] / 1024:.0f} MiB, {l['cpu_seconds']:.1f} s of CPU")
PY

"$stobench" bench-report "$out/step_cost.json" --study "$out/monte_carlo_throughput.json" \
  --long-log "$out/long_log_identification.json" --complete --out "$out/step_cost.md"
