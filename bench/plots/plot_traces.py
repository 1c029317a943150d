#!/usr/bin/env python3
"""The paper's Fig. 2 for a study: the time series of a traced cell, drawn from its trace files alone.

Usage: plot_traces.py TABLE.json [OUT_DIR]
  <study>_trace_g<G>_r<R>.{png,pdf}  for every trace TRACES/g<G>_r<R>.csv beside the table (a study keeps
                                     them for the cells its scenario's "traces" names, docs/scenario.md):
                                     the true velocity and each estimator's estimate against time, and the
                                     velocity and position errors on a log scale
plot_table.py draws them with the table's other figures and captions them in figures.md.
"""
import csv
import json
import math
import re
import sys
from pathlib import Path

import figure_style as style

TRACE_NAME = re.compile(r"g(\d+)_r(\d+)\.csv")



def read_columns(path):
    """{column name: [float]} of a trace CSV (bench/io/trace_csv.h); nan and inf are read as such."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 3:
        raise style.NotDrawn(f"{path.name} holds {max(len(rows) - 1, 0)} sample(s), too few for a time series")
    header = rows[0]
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            sys.exit(f"plot_traces: {path}:{i}: {len(row)} values under {len(header)} column names; "
                     "the trace was cut or edited, run the cell again (stobench run --traces)")
    return {name: [float(r[c]) for r in rows[1:]] for c, name in enumerate(header)}


def coordinates(columns, name):
    """The columns of quantity NAME: [NAME] for one coordinate, [NAME_0, NAME_1, ...] for more."""
    if name in columns:
        return [columns[name]]
    found = []
    while f"{name}_{len(found)}" in columns:
        found.append(columns[f"{name}_{len(found)}"])
    return found


def largest_error(truth, estimate):
    """max over coordinates of |truth - estimate| per sample, as the metrics define e1, e2; NaN where zero
    (no place on a log axis) or not finite (a diverged estimate)."""
    errors = []
    for values in zip(*truth, *estimate):
        n = len(values) // 2
        e = max(abs(a - b) for a, b in zip(values[:n], values[n:]))
        errors.append(e if math.isfinite(e) and e > 0 else math.nan)
    return errors


def series(columns, labels):
    """{label: (velocity estimate of coordinate 0, |e2|, |e1|)} and the truth's velocity of coordinate 0
    (None when each estimator closed its own loop and has its own truth, LABEL:q)."""
    shared = coordinates(columns, "qdot")
    out = {}
    for label in labels:
        q_hat, qdot_hat = coordinates(columns, f"{label}:q_hat"), coordinates(columns, f"{label}:qdot_hat")
        q = coordinates(columns, f"{label}:q") or coordinates(columns, "q")
        qdot = coordinates(columns, f"{label}:qdot") or shared
        if not (q_hat and qdot_hat and q and qdot):
            sys.exit(f"plot_traces: no columns {label}:q_hat, {label}:qdot_hat and its truth in the trace; "
                     "is it a trace of this study?")
        out[label] = (qdot_hat[0], largest_error(qdot, qdot_hat), largest_error(q, q_hat))
    return out, (shared[0] if shared else None)


def velocity_limits(truth, estimates):
    """The velocity panel spans the truth (or the estimates, without one) and half its range again on each
    side, so one estimate's peak does not flatten the others; returns (low, high)."""
    values = style.finite(truth if truth is not None else [v for e in estimates for v in e])
    low, high = min(values), max(values)
    pad = 0.5 * (high - low) or 1.0
    return low - pad, high + pad


def about_trace(path):
    """The trace's own description beside it (g<G>_r<R>.json: its cell, stride and grid point's parameters)."""
    about = path.with_suffix(".json")
    try:
        return json.loads(about.read_text())
    except (OSError, ValueError) as e:
        sys.exit(f"plot_traces: {about}: {e}; a trace is published with the .json beside it "
                 "(stobench run writes both: run the cell again with --traces)")


def plot_trace(table, path, out):
    columns = read_columns(path)
    about = about_trace(path)
    g, r, stride = about["grid_index"], about["replicate"], about["stride"]
    styles = style.estimator_styles(table)
    by_label, truth = series(columns, list(styles))
    if not any(style.finite(e2 + e1) for _, e2, e1 in by_label.values()):
        raise style.NotDrawn(f"{path.name}: every estimate equals the truth or diverged at every sample")
    t = columns["t"]
    unit = style.position_unit(table)
    fig, axes, legend_ax = style.figure_with_legend(style.PAGE, 6.2, 3, 1)
    v_ax, e2_ax, e1_ax = axes[:, 0]
    if truth is not None:
        # A wide grey band under the estimates: black is an estimator's colour (figure_style.py).
        v_ax.plot(t, truth, color=style.REFERENCE_COLOUR, linewidth=3.0, alpha=0.5, label="truth", zorder=0)
    for label, (qdot_hat, e2, e1) in by_label.items():
        line = {k: v for k, v in styles[label].items() if k != "marker"}
        v_ax.plot(t, qdot_hat, label=label, **line)
        e2_ax.plot(t, e2, label=label, **line)
        e1_ax.plot(t, e1, label=label, **line)
    v_ax.set_ylim(*velocity_limits(truth, [s[0] for s in by_label.values()]))
    joints = len(coordinates(columns, f"{next(iter(by_label))}:qdot_hat"))
    v_ax.set_ylabel(style.with_unit("velocity" + (" of joint 1" if joints > 1 else ""), unit and f"{unit}/s"))
    e2_ax.set_ylabel(style.with_unit("velocity error |e2|", unit and f"{unit}/s"))
    e1_ax.set_ylabel(style.with_unit("position error |e1|", unit))
    for ax in (e2_ax, e1_ax):
        ax.set_yscale("log")
    for ax in (v_ax, e2_ax):
        ax.tick_params(labelbottom=False)
    e1_ax.set_xlabel("t [s]")
    style.legend_below(legend_ax, v_ax, columns=5)
    point = ", ".join(style.sweep_value(name, about["parameters"][p], u) for p, name, u in style.sweep_axes(table))
    where = f"grid point {g}: {point}" if point else "no sweep"
    fig.suptitle(f"{table['study']}: estimates and errors against time\n{where}; replicate {r}")
    png = style.save(fig, out / f"{table['study']}_trace_g{g}_r{r}")
    return png, (f"The time series of one cell ({where}; replicate {r}, seed {about['seed']}), every {stride}th "
                 "sample: the true velocity and each estimator's estimate (the axis spans the truth's range and "
                 "half of it again on each side; larger peaks run off it), and the velocity and position errors "
                 "on a log scale (the largest over the coordinates, as the metrics define them; a gap is an error "
                 "of exactly zero or a diverged estimate). Drawn from the trace file alone.")


def plot_traces(table, traces_dir, out):
    """[(png path, caption) or (trace name, NotDrawn)] for every trace in TRACES_DIR, in name order."""
    drawn = []
    for path in sorted(traces_dir.glob("g*_r*.csv")) if traces_dir.is_dir() else []:
        if not TRACE_NAME.fullmatch(path.name):
            continue
        try:
            drawn.append(plot_trace(table, path, out))
        except style.NotDrawn as why:
            drawn.append((path.name, why))
    return drawn


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    table_path = Path(sys.argv[1])
    table = json.loads(table_path.read_text())
    for path, caption in plot_traces(table, table_path.parent / "traces",
                                     Path(sys.argv[2]) if len(sys.argv) == 3 else table_path.parent):
        print(f"  {path}: {caption}")


if __name__ == "__main__":
    main()
