#!/usr/bin/env python3
"""Accuracy against cost per step, across estimators: a study's velocity error next to the step
cost Google Benchmark measured (scripts/bench.sh), rendered from the two JSON files alone.

Usage: plot_pareto.py TABLE.json STEP_COST.json [OUT_DIR]
  <study>_pareto.{png,pdf}  per estimator of the study's first grid point: median RMS velocity
                            error after convergence (5-95 % bar) against the median CPU time of
                            one step of its benchmark on the paper's model
                            (StepCost/<name>_paper_n1), or on the n = 1 benchmark model where
                            it has none (StepCost/<name>_n1); the estimators no other one beats
                            on both are joined as the Pareto front
An estimator without a step-cost benchmark, or that did not converge, is left out and named in
the figure's caption on standard output.
"""
import json
import sys
from pathlib import Path

import figure_style as style

# The step-cost benchmarks of each estimator kind (bench/timing/step_cost_benchmark.cc and
# step_cost_baselines_benchmark.cc), in order of preference: the estimator on the paper's own model
# (PlantNominalModel<Pendulum>, the rows named *_paper_n1) where there is one, else on the n = 1
# benchmark model.
BENCHMARKS_OF_KIND = {
    "super_twisting": ("sto_paper_explicit_euler_n1", "sto_explicit_euler_n1"),
    "super_twisting_semi_implicit": ("sto_paper_semi_implicit_n1", "sto_semi_implicit_n1"),
    "super_twisting_implicit": ("sto_paper_implicit_n1", "sto_implicit_n1"),
    "levant": ("levant_n1",),
    "luenberger": ("luenberger_paper_n1", "luenberger_n1"),
    "high_gain": ("high_gain_paper_n1", "high_gain_n1"),
    "ekf": ("ekf_paper_n1", "ekf_n1"),
    "ekf_friction": ("ekf_friction_paper_n1",),
    "kalman": ("kalman_n1",),
    "kalman_ca": ("kalman_ca_n1",),
}


def ns_per_step(step_cost):
    """{benchmark name: median CPU ns of one step}, from the median aggregates of StepCost/*."""
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    return {b["run_name"].removeprefix("StepCost/"): b["cpu_time"] * scale[b["time_unit"]] / b["steps"]
            for b in step_cost["benchmarks"]
            if b["run_name"].startswith("StepCost/") and b.get("aggregate_name") == "median"}


def points(table, costs):
    """[(label, ns per step, (median, q05, q95))] and the labels left out, with why."""
    kinds = {spec.get("label", spec["name"]): style.estimator_kind(spec) for spec in table["scenario"]["estimators"]}
    found, left_out = [], []
    for row in table["rows"]:
        if row["grid_index"] != 0:
            continue
        label = row["estimator"]
        benchmark = next((b for b in BENCHMARKS_OF_KIND.get(kinds[label], ()) if b in costs), None)
        rms = row["velocity"]["rms_after_convergence"]
        if benchmark is None:
            left_out.append(f"{label} (no step-cost benchmark)")
        elif rms["median"] is None:
            left_out.append(f"{label} (did not converge)")
        else:
            found.append((label, costs[benchmark], (rms["median"], rms["q05"], rms["q95"])))
    return found, left_out


def pareto_front(found):
    """The points no other one beats on both cost and error, by increasing cost."""
    front = []
    for _, cost, (error, _, _) in sorted(found, key=lambda p: (p[1], p[2][0])):
        if not front or error < front[-1][1]:
            front.append((cost, error))
    return front


def plot(table, step_cost, out):
    found, left_out = points(table, ns_per_step(step_cost))
    if len(found) < 2:
        sys.exit(f"plot_pareto: {table['study']}: fewer than two estimators with a cost and an error")
    styles = style.estimator_styles(table)
    unit = style.position_unit(table)
    fig, axes, legend_ax = style.figure_with_legend(style.COLUMN, 3.6, 1, 1)
    ax = axes[0][0]
    front = pareto_front(found)
    ax.plot([c for c, _ in front], [e for _, e in front], color=style.REFERENCE_COLOUR, lw=0.8, zorder=1,
            drawstyle="steps-post", label="_front")
    for label, cost, (median, q05, q95) in found:
        kw = styles[label]
        ax.errorbar([cost], [median], yerr=[[median - q05], [q95 - median]], fmt="none", color=kw["color"],
                    capsize=2)
        ax.plot([cost], [median], color=kw["color"], marker=kw["marker"], markerfacecolor=kw["markerfacecolor"],
                linestyle="none", label=label, markersize=5)
    ax.set_xscale("log")
    style.plain_log_axis(ax.xaxis)
    ax.set_yscale("log")
    ax.set_xlabel("CPU time of one step, n = 1 [ns]")
    ax.set_ylabel(style.with_unit("RMS velocity error", unit and f"{unit}/s"))
    style.legend_below(legend_ax, ax, columns=2)
    fig.suptitle(f"{table['study']}: accuracy against cost per step")
    path = style.save(fig, out / f"{table['study']}_pareto")
    caption = ("Median RMS velocity error after convergence (5-95 % bar) against the median CPU time of one step "
               f"(results/bench/step_cost.json, {step_cost['context']['cpu_model']}); the grey steps join the "
               "Pareto front.")
    if left_out:
        caption += " Not shown: " + ", ".join(left_out) + "."
    return path, caption


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    table_path, cost_path = Path(sys.argv[1]), Path(sys.argv[2])
    table = json.loads(table_path.read_text())
    step_cost = json.loads(cost_path.read_text())
    path, caption = plot(table, step_cost, Path(sys.argv[3]) if len(sys.argv) == 4 else table_path.parent)
    print(f"  wrote {path}: {caption}")


if __name__ == "__main__":
    main()
