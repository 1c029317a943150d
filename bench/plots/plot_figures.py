#!/usr/bin/env python3
"""Figures rendered from the published result files (never recomputed here).

Usage: plot_figures.py RESULTS_DIR
  paper_example/trace.csv   -> paper_example/fig2_velocity_error (the paper's Fig. 2)
                               paper_example/fig3_velocity       (the paper's Fig. 3)
  theorem2/theorem2.json    -> theorem2/theorem2_loglog
  discretizations/discretizations.json -> discretizations/discretizations
  stick_slip/trace.csv      -> stick_slip/stick_slip (if present: `stobench stick-slip`)
Each figure is written as .png and .pdf (figure_style.py).
"""
import csv
import json
import sys
from pathlib import Path

import figure_style as style

STO = style.kind_style("super_twisting")["color"]


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_figures: {path} has no rows")
    return {name: [float(r[name]) for r in rows] for name in rows[0]}


def plot_paper_example(directory):
    trace = read_trace(directory / "trace.csv")
    t = trace["t"]
    error = [a - b for a, b in zip(trace["qdot"], trace["qdot_hat"])]

    fig, ax = style.figure(style.COLUMN, 2.6)
    ax.plot(t, error, color=STO)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("velocity error x2 − x̂2 [rad/s]")
    ax.set_title("Fig. 2 reproduced: velocity estimation error")
    style.save(fig, directory / "fig2_velocity_error")

    fig, ax = style.figure(style.COLUMN, 2.6)
    ax.plot(t, trace["qdot"], color=style.TRUTH_COLOUR, label="real x2")
    ax.plot(t, trace["qdot_hat"], color=STO, linestyle="--", label="estimated x̂2")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("velocity [rad/s]")
    ax.set_title("Fig. 3 reproduced: real and estimated velocity")
    ax.legend()
    style.save(fig, directory / "fig3_velocity")


def plot_theorem2(directory):
    doc = json.loads((directory / "theorem2.json").read_text())
    results = doc["results"]
    deltas = [p["delta"] for p in results["points"]]
    e1 = [p["max_position_error"] for p in results["points"]]
    e2 = [p["max_velocity_error"] for p in results["points"]]
    fig, ax = style.figure(style.COLUMN, 3.0)
    ax.loglog(deltas, e1, "o-", color=STO, label=f"max |e1| [rad], slope {results['position_slope']:.3f}")
    ax.loglog(deltas, e2, "s--", color=STO, label=f"max |e2| [rad/s], slope {results['velocity_slope']:.3f}")
    ax.loglog(deltas, [results["gamma1"] * d**2 for d in deltas], "-", color=style.REFERENCE_COLOUR, lw=0.6,
              label=f"γ1 δ², γ1 = {results['gamma1']:.3g}")
    ax.loglog(deltas, [results["gamma2"] * d for d in deltas], "--", color=style.REFERENCE_COLOUR, lw=0.6,
              label=f"γ2 δ, γ2 = {results['gamma2']:.3g}")
    ax.set_xlabel("sampling interval δ [s]")
    ax.set_ylabel("max error after convergence")
    ax.set_title("Theorem 2: |e1| ≤ γ1 δ², |e2| ≤ γ2 δ")
    ax.legend()
    ax.grid(True, which="both")
    style.save(fig, directory / "theorem2_loglog")


def plot_discretizations(directory):
    doc = json.loads((directory / "discretizations.json").read_text())
    results = doc["results"]
    slopes = {f["discretization"]: f for f in results["fits"]}
    schemes = list(slopes)
    fig, axes = style.figure(style.PAGE, 5.0, nrows=2, ncols=2)
    panels = [
        (axes[0][0], "max_position_error", "max |e1| after convergence [rad]", "position_slope", True),
        (axes[0][1], "max_velocity_error", "max |e2| after convergence [rad/s]", "velocity_slope", True),
        (axes[1][0], "chattering_ratio", "total variation of x̂2 / of x2", None, False),
        (axes[1][1], "ns_per_step", "cost of one step [ns]", None, False),
    ]
    for ax, key, label, slope_key, loglog in panels:
        for scheme in schemes:
            points = [p for p in results["points"] if p["discretization"] == scheme and p[key] is not None]
            if not points:
                continue
            name = scheme
            if slope_key and slopes[scheme][slope_key] is not None:
                name += f", slope {slopes[scheme][slope_key]:.2f}"
            plot = ax.loglog if loglog else ax.semilogx
            plot([p["delta"] for p in points], [p[key] for p in points], label=name,
                 **style.kind_style(style.DISCRETIZATION_KIND[scheme]))
        ax.set_xlabel("sampling interval δ [s]")
        ax.set_ylabel(label)
        ax.grid(True, which="both")
        ax.legend()
    axes[1][1].set_ylim(bottom=0)
    fig.suptitle("Super-twisting observer discretizations on the paper's pendulum")
    style.save(fig, directory / "discretizations")


def plot_stick_slip(directory):
    trace = read_trace(directory / "trace.csv")
    config = json.loads((directory / "stick_slip.json").read_text())["config"]
    t = trace["t"]
    fig, (ax_v, ax_f) = style.figure(style.COLUMN, 3.6, nrows=2, sharex=True)
    ax_v.plot(t, trace["qdot"], color=style.TRUTH_COLOUR)
    ax_v.axhline(config["drive_velocity"], color=style.REFERENCE_COLOUR, ls=":", label="drive velocity $v_d$")
    ax_v.set_ylabel("block velocity [m/s]")
    ax_v.legend(loc="upper right")
    ax_f.plot(t, trace["spring_force"], color=style.TRUTH_COLOUR)
    ax_f.axhline(config["static_friction"], color=style.REFERENCE_COLOUR, ls="--", label="static level $F_s$")
    ax_f.axhline(config["coulomb"], color=style.REFERENCE_COLOUR, ls=":", label="Coulomb level $F_c$")
    ax_f.set_xlabel("t [s]")
    ax_f.set_ylabel("spring force [N]")
    ax_f.legend(loc="lower right")
    law = "Coulomb + stiction" if config["law"] == "coulomb_viscous" else "LuGre"
    ax_v.set_title(f"Stick-slip rig, {law}: m = {config['mass']:g} kg, k = {config['stiffness']:g} N/m")
    style.save(fig, directory / "stick_slip")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    results = Path(sys.argv[1])
    plot_paper_example(results / "paper_example")
    plot_theorem2(results / "theorem2")
    plot_discretizations(results / "discretizations")
    if (results / "stick_slip" / "trace.csv").exists():
        plot_stick_slip(results / "stick_slip")
    print(f"  wrote the figures under {results}")


if __name__ == "__main__":
    main()
