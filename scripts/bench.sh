#!/usr/bin/env bash
# The long benchmarks, which demo.sh does not run (docs/benchmarks.md):
#  1. stobench_benchmarks: the step cost of every estimator against its hand-written floor, and the
#     whole simulation against a floor loop with the same plant; REPETITIONS runs (default 5) of
#     each, medians kept, to results/bench/step_cost.json, rendered to results/bench/step_cost.md;
#  2. the Monte Carlo study bench/scenarios/monte_carlo_throughput.json (SEEDS seeds, default
#     1000) with `stobench run --threads 2`, timed, to results/bench/monte_carlo_throughput.json.
# Usage: scripts/bench.sh [build-dir]. Takes about 10 minutes (after the build); on a shared
# machine, run it when the load is low (the JSON records the load average).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$(realpath -m "${1:-$repo/build}")"
repetitions="${REPETITIONS:-5}"
seeds="${SEEDS:-1000}"
# Relative paths, so the rendered report names its input as it is in the repository.
cd "$repo"
out="results/bench"
mkdir -p "$out"

bash "$repo/scripts/install_deps.sh"
cmake -S "$repo" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DSTOBENCH_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build_dir" --target stobench stobench_benchmarks --parallel "$(nproc)"

"$build_dir/bench/stobench_benchmarks" --benchmark_repetitions="$repetitions" \
  --benchmark_report_aggregates_only=true --benchmark_out="$out/step_cost.json" --benchmark_out_format=json
"$build_dir/bench/stobench" bench-report "$out/step_cost.json" --out "$out/step_cost.md"

# The study runs in a fresh directory: an existing one would be resumed, not run.
study_dir="$(mktemp -d)"
trap 'rm -rf "$study_dir"' EXIT
scenario="$study_dir/monte_carlo_throughput.json"
/usr/bin/python3 - "$repo/bench/scenarios/monte_carlo_throughput.json" "$scenario" "$seeds" <<'PY'
import json, sys
scenario = json.load(open(sys.argv[1]))
scenario["seeds"]["count"] = int(sys.argv[3])
json.dump(scenario, open(sys.argv[2], "w"), indent=1)
PY
load="$(cut -d' ' -f1-3 /proc/loadavg)"
start="$(date +%s.%N)"
# CPU time too: on a shared machine the wall time also counts the other users' load.
/usr/bin/time -f "%U %S" -o "$study_dir/cpu" "$build_dir/bench/stobench" run "$scenario" --threads 2 --out "$study_dir/out"
end="$(date +%s.%N)"
/usr/bin/python3 - "$out/monte_carlo_throughput.json" "$start" "$end" "$seeds" "$load" "$(git -C "$repo" rev-parse HEAD)" \
  "$(cat "$study_dir/cpu")" "$(cut -d' ' -f1-3 /proc/loadavg)" <<'PY'
import json, sys
path, start, end, seeds, load, commit, cpu, load_after = sys.argv[1:]
wall = float(end) - float(start)
cpu_seconds = sum(float(x) for x in cpu.split())
json.dump({"scenario": "bench/scenarios/monte_carlo_throughput.json", "seeds": int(seeds), "threads": 2,
           "wall_seconds": round(wall, 2), "cpu_seconds": round(cpu_seconds, 2),
           "cells_per_second": round(int(seeds) / wall, 2),
           "target_seconds_for_1000_seeds": 30, "load_average_before": load, "load_average_after": load_after,
           "git_commit": commit},
          open(path, "w"), indent=1)
print(f"Monte Carlo study: {seeds} seeds in {wall:.1f} s on 2 threads ({cpu_seconds:.1f} s of CPU)")
PY
