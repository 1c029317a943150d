#!/usr/bin/env bash
# `stobench slurm` against a real Slurm: one local node, its munged, slurmctld and slurmd started
# here from a generated slurm.conf in a temporary directory. It submits tests/cluster/small_study.json
# as a 3-task array with its merge job and passes when
#   - a task that fails (its output directory cannot be created) makes Slurm cancel the merge job;
#   - resubmitting that task alone (--tasks) runs it and the merge, and the merged table's rows are
#     byte-identical to a single-machine run, and its table.md too;
#   - after one cell of one shard is lost, the same command reruns that cell only, and the table
#     merged again is the same.
# Every daemon it starts is stopped by process id on exit, and the temporary directory removed.
# A daemon that does not start fails the test with its log. Needs root (the daemons run as root,
# as in a container without systemd); installs slurm-wlm and munge if missing.
# Usage: tests/cluster/slurm_study_test.sh [STOBENCH]   (default: build/bench/stobench)
# STOBENCH_SLURM_TIMEOUT: seconds to wait for each round of jobs (default 90).
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
name="slurm_study_test"
fail() {
  echo "$name: FAILED: $*" >&2
  exit 1
}
binary="$(realpath -m "${1:-$repo/build/bench/stobench}")"
[ -x "$binary" ] || fail "no stobench binary at $binary (build it first: scripts/build.sh)"
[ "$(id -u)" -eq 0 ] || fail "run as root: the test starts Slurm's daemons as root"
bash "$repo/scripts/install_deps.sh"  # slurm-wlm and munge among the packages
timeout_seconds="${STOBENCH_SLURM_TIMEOUT:-90}"
scenario="$repo/tests/cluster/small_study.json"
study="cluster_small_study"

# Everything lives under one temporary directory. munged wants the directory of its socket to be
# searchable by everyone, and its key readable by root only.
work="$(mktemp -d "${TMPDIR:-/tmp}/stobench-slurm.XXXXXX")"
chmod 755 "$work"
mkdir -p "$work/run" "$work/log" "$work/state" "$work/spool" "$work/munge"
chmod 700 "$work/munge"
daemon_pids=()
job_ids=()
cleanup() {
  local status=$?
  if [ ${#job_ids[@]} -gt 0 ]; then  # jobs left running (a failure, a timeout) end before slurmd
    scancel "${job_ids[@]}" 2>/dev/null || true
    for _ in $(seq 50); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.2; done
  fi
  local i pid
  for ((i = ${#daemon_pids[@]} - 1; i >= 0; i--)); do  # slurmd, slurmctld, then munged
    pid="${daemon_pids[$i]}"
    kill "$pid" 2>/dev/null || continue
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  rm -rf "$work"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# The last lines of a daemon's log and of what it printed, then a failure.
fail_with_log() {
  local daemon="$1"
  shift
  echo "$name: $daemon: $*; its log:" >&2
  tail -n 40 "$work/log/$daemon.log" "$work/log/$daemon.out" >&2 2>/dev/null || true
  fail "$daemon: $*"
}

# Waits up to $2 seconds for the command $3... to succeed while the daemon of pid $1 lives.
wait_until() {
  local pid="$1" seconds="$2"
  shift 2
  local deadline=$(($(date +%s) + seconds))
  until "$@" >/dev/null 2>&1; do
    kill -0 "$pid" 2>/dev/null || return 1
    [ "$(date +%s)" -lt "$deadline" ] || return 1
    sleep 0.2
  done
}

# munged, with its key, socket, pid, seed and log in the temporary directory.
mungekey --create --keyfile="$work/munge/munge.key"
socket="$work/run/munge.socket"
munged --foreground --key-file="$work/munge/munge.key" --socket="$socket" --pid-file="$work/run/munged.pid" \
  --seed-file="$work/munge/munged.seed" --log-file="$work/log/munged.log" >"$work/log/munged.out" 2>&1 &
daemon_pids+=($!)
munge_works() { munge --no-input --socket="$socket" | unmunge --socket="$socket"; }
wait_until "${daemon_pids[-1]}" 20 munge_works || fail_with_log munged "did not start"

# Two free ports on the loopback, for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(python3 -c '
import socket
sockets = [socket.socket() for _ in range(2)]
for s in sockets: s.bind(("127.0.0.1", 0))
print(*(s.getsockname()[1] for s in sockets))')
node="stobench0"
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<EOF
# One local node for tests/cluster/slurm_study_test.sh: no cgroups, no accounting, root everywhere.
ClusterName=stobench-test
SlurmctldHost=$(hostname -s)(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -c -f "$SLURM_CONF" >"$work/log/slurmctld.out" 2>&1 &
daemon_pids+=($!)
controller_up() { scontrol ping | grep -q 'is UP'; }
wait_until "${daemon_pids[-1]}" 30 controller_up || fail_with_log slurmctld "did not start"

slurmd -D -N "$node" -f "$SLURM_CONF" >"$work/log/slurmd.out" 2>&1 &
daemon_pids+=($!)
node_idle() { [ "$(sinfo -h -n "$node" -o %T)" = "idle" ]; }
wait_until "${daemon_pids[-1]}" 30 node_idle || fail_with_log slurmd "did not register its node as idle"

out="$work/out"
# Submits the study as a user does, with the stobench slurm options $1 (word-split), waits for its
# jobs to leave the queue and checks that the merge job ended in state $2. Sets last_array.
submit_and_wait() {
  local options="$1" merge_state="$2" submitted
  # shellcheck disable=SC2086
  submitted="$(cd / && "$binary" slurm "$scenario" --shards 3 --out "$out" $options -- --time=5)"
  echo "$submitted"
  local array merge
  read -r array merge < <(sed -nE 's/.*job array ([0-9]+) .* merge job ([0-9]+) .*/\1 \2/p' <<<"$submitted") || true
  [ -n "$merge" ] || fail "stobench slurm printed no job ids"
  job_ids+=("$array" "$merge")
  local deadline=$(($(date +%s) + timeout_seconds))
  while [ -n "$(squeue -h -j "$array,$merge" 2>/dev/null)" ]; do
    if [ "$(date +%s)" -ge "$deadline" ]; then
      squeue >&2 || true
      tail -n 20 "$out"/slurm/*.log >&2 || true
      fail_with_log slurmctld "jobs $array and $merge still queued after $timeout_seconds s"
    fi
    sleep 0.5
  done
  if ! scontrol show job "$merge" | grep -q "JobState=$merge_state"; then
    scontrol show job "$array" >&2 || true
    scontrol show job "$merge" >&2 || true
    tail -n 20 "$out"/slurm/*.log >&2 || true
    fail "the merge job $merge did not end $merge_state"
  fi
  last_array="$array"
}

# The log of task $1 of the last array.
task_log() { cat "$out/slurm/$study-${last_array}_$1.log"; }

# The rows of two tables, every number compared as written: exit 1 and the first difference if not.
same_rows() {
  python3 - "$1" "$2" <<'EOF'
import json, sys
rows = [json.load(open(p), parse_float=str, parse_int=str)["rows"] for p in sys.argv[1:]]
if len(rows[0]) != len(rows[1]):
    sys.exit(f"{len(rows[0])} rows against {len(rows[1])}")
for i, (a, b) in enumerate(zip(*rows)):
    if a != b:
        sys.exit(f"row {i} differs:\n  {json.dumps(a)}\n  {json.dumps(b)}")
EOF
}

started="$(date +%s)"
# Task 1 fails: its output directory is a file. Slurm cancels the merge.
mkdir -p "$out/shards"
touch "$out/shards/1"
submit_and_wait "" CANCELLED
task_log 1 | grep -q "stobench: run failed: cannot create directory" || fail "task 1 did not fail: $(task_log 1)"
# The README's way to find the tasks that did not finish.
unfinished="$(grep -L "this shard is done" "$out/slurm/$study-${last_array}"_*.log)"
[ "$unfinished" = "$out/slurm/$study-${last_array}_1.log" ] || fail "grep -L found the logs '$unfinished', not task 1's"
merged="$out/$study/table.json"
[ ! -e "$merged" ] || fail "a table was merged although task 1 failed"

# The failed task alone, resubmitted: it runs, then the merge.
rm "$out/shards/1"
submit_and_wait "--tasks 1" COMPLETED
[ ! -e "$out/slurm/$study-${last_array}_0.log" ] || fail "--tasks 1 ran task 0 too"
task_log 1 | grep -q "2 cells in this shard, 0 resumed from disk, 2 run" || fail "task 1 did not run: $(task_log 1)"
"$binary" run "$scenario" --out "$work/single" --quiet >/dev/null
[ -f "$merged" ] || fail "no merged table at $merged"
same_rows "$merged" "$work/single/$study/table.json" || fail "the merged rows differ from the single-machine run"
cmp "$out/$study/table.md" "$work/single/$study/table.md" || fail "the merged table.md differs from the single run's"
echo "$name: a failed task cancels the merge; rerun alone, the merged rows are the single-machine rows ($(($(date +%s) - started)) s)"

# A lost cell: the same command reruns it, and only it.
lost="$(find "$out/shards/0/$study/cells" -name '*.json' | sort | head -n 1)"
rm "$lost" "$merged"
submit_and_wait "" COMPLETED
task_log 0 | grep -q "2 cells in this shard, 1 resumed from disk, 1 run" ||
  fail "task 0 did not rerun only the lost cell: $(task_log 0)"
for task in 1 2; do
  task_log "$task" | grep -q "2 cells in this shard, 2 resumed from disk, 0 run" ||
    fail "task $task reran finished cells: $(task_log "$task")"
done
same_rows "$merged" "$work/single/$study/table.json" || fail "the rows merged after the rerun differ"
echo "$name: passed; a resubmission reran only the lost cell ($(($(date +%s) - started)) s of jobs)"
