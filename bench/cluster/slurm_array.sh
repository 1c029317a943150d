#!/usr/bin/env bash
# An example Slurm job array for one stobench study split across N machines:
#   sbatch --array=0-7 bench/cluster/slurm_array.sh bench/scenarios/noise_sensitivity.json /shared/results 8
# Each task runs its shard into its own directory; when all are done, join them on any machine:
#   stobench merge /shared/results/shard-*/noise_sensitivity --out /shared/results/noise_sensitivity.json
# A failed or pre-empted task can simply be resubmitted: finished cells are kept and skipped.
#SBATCH --job-name=stobench
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
set -euo pipefail
scenario="$1"
out_root="$2"
shards="$3"
shard="${SLURM_ARRAY_TASK_ID:?run this script as a Slurm array task (sbatch --array=0-$((shards - 1)))}"
exec "$(dirname "$0")/../../build/bench/stobench" run "$scenario" --out "$out_root/shard-$shard" \
  --shard "$shard/$shards" --threads "${SLURM_CPUS_PER_TASK:-0}" --quiet
