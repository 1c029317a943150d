#!/usr/bin/env bash
# The main job on built-in defaults: installs what is missing, builds, and regenerates results/:
# the paper's example (Fig. 2, Fig. 3) with every estimator, Theorem 2's accuracy orders, the
# discretization study, a stick-slip run, a friction identification from a generated log, the
# EMPS benchmark's reference fit, observers and closed-loop replay (when its files are on the machine), gains tuned by optimization,
# and the built-in studies of bench/scenarios/.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$repo/build"
bash "$repo/scripts/build.sh" "$build_dir"
stobench="$build_dir/bench/stobench"
# Debian's python3 carries python3-matplotlib; a python3 earlier on PATH (pyenv, venv) may not.
python=/usr/bin/python3

cd "$repo"
echo "== the paper's example and Theorem 2"
"$stobench" paper --out results/paper_example
"$stobench" theorem2 --out results/theorem2
echo "== discretizations of the super-twisting observer"
"$stobench" discretizations --out results/discretizations --timing-seconds 0.2
echo "== a stick-slip run"
"$stobench" stick-slip --out results/stick_slip
"$python" bench/plots/plot_figures.py results

echo "== friction identification: log -> identify -> gains -> observer run"
"$stobench" simulate-log stribeck_joint --noise 1e-4 --quantization 1e-4 --outliers 0.01 --outlier-size 0.02 \
  --out results/identification/log.csv
"$stobench" identify results/identification/log.csv --model lugre_static --inertia 1 --out results/identification/id.json
"$python" bench/plots/plot_identification.py results/identification/id.json
rm -rf "$build_dir/studies/identified_observers"
"$stobench" run results/identification/observer_study.json --out "$build_dir/studies" --quiet \
  --identification results/identification/id.json=sto_condition5 \
  --identification results/identification/id.json=sto_levant:levant \
  --identification results/identification/id.json=levant
cp "$build_dir/studies/identified_observers/table.json" "$build_dir/studies/identified_observers/table.md" \
  results/identification/

echo "== a real machine: the EMPS benchmark"
# Its files are not part of the repository (README: where to get them); the logs converted from
# them stay in build/, only the fits, the observers' tables and a figure are published.
if emps_dir="$("$python" -c 'import sys; sys.path.insert(0, "bench/datasets"); import emps; print(emps.data_dir())' 2>/dev/null)"; then
  "$python" bench/datasets/emps.py --data-dir "$emps_dir" --out "$build_dir/emps"
  mkdir -p results/emps
  (cd "$build_dir/emps" && "$stobench" idim DATA_EMPS.csv --offset --validate DATA_EMPS_PULSES.csv \
    --out "$repo/results/emps/idim.json")
  # The observers on the real encoder, with the gains and model of the project's own fit of DATA_EMPS,
  # against the non-causal zero-phase reference velocity; the traces hold the data, so only the
  # tables, the fit's parameters, one figure and its window of the estimates are published. The
  # rules' noise is the encoder's own: its resolution of 5e-8 m over sqrt(12). No law comparison: the log shows no Stribeck dip, so
  # the Stribeck fit, which costs nine times the chosen one, ends "not identifiable" and compares nothing.
  # Independent shooting segments: the log is closed-loop, and the linked segments' free simulation
  # drifts (docs/identification.md); that fit is published beside it for the comparison.
  (cd "$build_dir/emps" && "$stobench" identify DATA_EMPS.csv --model coulomb_viscous --offset --no-law-comparison \
    --independent-segments --out id.json)
  cp "$build_dir/emps/id.json" results/emps/id.json
  (cd "$build_dir/emps" && "$stobench" identify DATA_EMPS.csv --model coulomb_viscous --offset --no-law-comparison \
    --out id_linked_segments.json)
  cp "$build_dir/emps/id_linked_segments.json" results/emps/id_linked_segments.json
  for run in DATA_EMPS DATA_EMPS_PULSES; do
    (cd "$build_dir/emps" && "$stobench" estimate "$run.csv" --identification id.json --reference zero_phase \
      --noise-std 1.443e-8 --out "estimate_$run")
    cp "$build_dir/emps/estimate_$run/summary.json" "results/emps/observers_$run.json"
    cp "$build_dir/emps/estimate_$run/summary.md" "results/emps/observers_$run.md"
  done
  "$python" bench/plots/plot_estimates.py "$build_dir/emps/estimate_DATA_EMPS/summary.json" results/emps/observers 2.9 3.5
  # The figure's window as numbers: the observers' outputs and the reference velocity only, no measured column.
  "$python" bench/datasets/emps_window.py "$build_dir/emps/estimate_DATA_EMPS/summary.json" \
    results/emps/observers_DATA_EMPS_window.csv 2.9 3.5
  # The closed loop simulated again from its recorded reference (stobench replay), with the benchmark's
  # published estimates and with the project's fit: the relative errors of position and velocity, and a
  # figure; the traces hold the data and stay in build/.
  for run in DATA_EMPS DATA_EMPS_PULSES; do
    (cd "$build_dir/emps" && "$stobench" replay "$run.csv" --parameters published=95.1089,203.5034,20.3935,-3.1648 \
      --identification id.json=id --out "replay_$run")
    cp "$build_dir/emps/replay_$run/summary.json" "results/emps/closed_loop_$run.json"
  done
  "$python" bench/plots/plot_closed_loop.py "$build_dir/emps/replay_DATA_EMPS/summary.json" results/emps/closed_loop \
    2.5 6.5
else
  echo "EMPS skipped: its files are not here; download them from nonlinearbenchmark.org and set STOBENCH_EMPS_DIR (README)"
fi

# A study is run from scratch in build/studies (a rerun there would resume old cells); only its
# table, the traces its scenario keeps and its figures are published.
publish_study() {
  local scenario="$1" name
  shift
  name="$(basename "$scenario" .json)"
  rm -rf "$build_dir/studies/$name"
  "$stobench" run "$scenario" --out "$build_dir/studies" "$@"
  mkdir -p "results/studies/$name"
  cp "$build_dir/studies/$name/table.json" "$build_dir/studies/$name/table.md" "results/studies/$name/"
  rm -rf "results/studies/$name/traces"
  if [ -d "$build_dir/studies/$name/traces" ]; then cp -r "$build_dir/studies/$name/traces" "results/studies/$name/"; fi
  "$python" bench/plots/plot_table.py "results/studies/$name/table.json"
}

echo "== gains tuned by optimization: every estimator at its tuning rule and tuned from it"
# Tuned on seeds 101.. (4 to train, 4 held out), evaluated by the study on its own seeds 1..8.
tuned=super_twisting_tuned,super_twisting_semi_implicit_tuned,super_twisting_implicit_tuned,levant_tuned
tuned+=,luenberger_tuned,high_gain_tuned,ekf_tuned,ekf_friction_tuned,kalman_tuned,kalman_ca_tuned
rm -f results/tuned_gains/*.gains.json
"$stobench" tune bench/scenarios/tuned_gains.json --estimator "$tuned" --aggregate mean --time-weight 0.1 \
  --train-seeds 4 --test-seeds 4 --seed 101 --max-evaluations 120 --out-dir results/tuned_gains
gains=()
for file in results/tuned_gains/*.gains.json; do gains+=(--gains "$file"); done
rm -rf "$build_dir/studies/tuned_gains"
"$stobench" run bench/scenarios/tuned_gains.json "${gains[@]}" --out "$build_dir/studies"
cp "$build_dir/studies/tuned_gains/table.json" "$build_dir/studies/tuned_gains/table.md" results/tuned_gains/
"$python" bench/plots/plot_tuned_gains.py results/tuned_gains/table.json results/tuned_gains

echo "== built-in studies"
# tuned_gains runs above with its tuned gains; monte_carlo_throughput is the 1000-seed timing of
# scripts/bench.sh, not a published study.
for scenario in bench/scenarios/*.json; do
  case "$(basename "$scenario")" in tuned_gains.json | monte_carlo_throughput.json) continue ;; esac
  publish_study "$scenario"
done
echo "== accuracy against cost per step (the step costs of scripts/bench.sh)"
"$python" bench/plots/plot_pareto.py results/studies/paper_example/table.json results/bench/step_cost.json
echo "== done: results/ is up to date"
