#!/usr/bin/env python3
"""A logged closed loop and its replay by `stobench replay`: the measured and simulated position and
velocity over a window, and the position error of each simulated model.

Usage: plot_closed_loop.py SUMMARY.json OUT_STEM T0 T1

SUMMARY.json is the summary `replay` writes, its traces beside it; the measured velocity is the
zero-phase reference the summary names.
"""
import json
import sys
from pathlib import Path

import figure_style as style

LINES = ("--", ":", "-.")


def plot_closed_loop(summary_path, out_stem, t0, t1):
    summary_path = Path(summary_path)
    summary = json.loads(summary_path.read_text())
    fig, (ax_q, ax_v, ax_e) = style.figure(style.PAGE, 5.4, nrows=3, sharex=True)
    for i, run in enumerate(summary["runs"]):
        trace = style.read_trace_window(summary_path.with_name(run["trace"]), t0, t1, "plot_closed_loop")
        if i == 0:
            ax_q.plot(trace["t"], [1e3 * q for q in trace["q"]], color=style.REFERENCE_COLOUR, lw=2.5,
                      label="measured")
            ax_v.plot(trace["t"], trace["qdot_reference"], color=style.REFERENCE_COLOUR, lw=2.5,
                      label="measured (zero-phase reference)")
        line = dict(color=style.TRUTH_COLOUR if i == 0 else f"C{i}", ls=LINES[i % len(LINES)], lw=0.9)
        errors = f"{100 * run['position_relative_error']:.2g} %, {100 * run['velocity_relative_error']:.2g} %"
        ax_q.plot(trace["t"], [1e3 * q for q in trace["q_sim"]], label=f"simulated, {run['label']}", **line)
        ax_v.plot(trace["t"], trace["qdot_sim"], label=f"simulated, {run['label']}", **line)
        error = [1e6 * (q - s) for q, s in zip(trace["q"], trace["q_sim"])]
        ax_e.plot(trace["t"], error, label=f"{run['label']}: {errors}", **line)
    ax_q.set_ylabel("position [mm]")
    ax_q.legend(loc="lower left", ncols=3)
    ax_v.set_ylabel("velocity [m/s]")
    ax_v.legend(loc="upper right", ncols=3)
    ax_e.set_ylabel("measured − simulated [µm]")
    ax_e.set_xlabel("t [s]")
    ax_e.legend(loc="upper center", ncols=2, title="relative error of position, velocity")
    print(f"wrote {style.save(fig, Path(out_stem))}")


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    plot_closed_loop(sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]))
