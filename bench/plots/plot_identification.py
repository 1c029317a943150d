#!/usr/bin/env python3
"""The fit plot of a friction identification, rendered from its files (never recomputed here).

Usage: plot_identification.py ID_JSON [PNG]
  reads ID_JSON (stobench identify --out) and the fit trace next to it (<stem>_fit.csv), and
  writes PNG (default <stem>_fit.png, and the same name in .pdf): measured vs simulated position on the sliding segments
  the simulation-error fit used, the residuals, and the fitted friction law.
"""
import csv
import json
import math
import sys
from pathlib import Path

import figure_style as style


def cell(value):
    return float(value) if value != "" else math.nan


def read_fit(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    if not rows:
        sys.exit(f"plot_identification: {path} has no rows")
    return {name: [cell(r[name]) for r in rows] for name in rows[0]}


def friction_force(model, v):
    """The fitted law, as in plants/coulomb_viscous_friction.h and plants/stribeck_friction.h."""
    f = model["friction"]
    sign = (v > 0) - (v < 0)
    if f["law"] == "coulomb_viscous":
        return f["coulomb"] * sign + f["viscous"] * v
    decay = math.exp(-abs(v / f["stribeck_velocity"]) ** f["shape"])
    return (f["coulomb"] + (f["static_friction"] - f["coulomb"]) * decay) * sign + f["viscous"] * v


def plot_identification(id_path, png_path=None):
    id_path = Path(id_path)
    doc = json.loads(id_path.read_text())
    joint = doc["results"]["joints"][0]
    fit = read_fit(id_path.with_name(id_path.stem + "_fit.csv"))
    png_path = Path(png_path) if png_path else id_path.with_name(id_path.stem + "_fit.png")
    t = fit["t"]

    fig, (ax_q, ax_r, ax_f) = style.figure(style.COLUMN, 5.4, nrows=3)
    ax_q.plot(t, fit["y"], color=style.REFERENCE_COLOUR, lw=2.0, label="measured y")
    ax_q.plot(t, fit["q_simulated"], color=style.TRUTH_COLOUR, lw=0.7, label="simulated q (sliding segments)")
    ax_q.set_ylabel("position [rad]")
    ax_q.legend(loc="best")
    ax_q.set_title(f"identified {doc['results']['options']['model']}: "
                   f"f+ = {joint['f_plus']['value']:.4g} (k = {joint['f_plus']['k_sigma']:g} σ)")
    ax_r.plot(t, fit["residual"], color=style.TRUTH_COLOUR, lw=0.5)
    ax_r.set_ylabel("q_sim − y [rad]")
    ax_r.set_xlabel("t [s]")
    vmax = joint["f_plus"]["velocity_range"]
    vs = [vmax * (i / 200.0 - 1.0) for i in range(401)]
    ax_f.plot(vs, [friction_force(joint["model"], v) for v in vs], color=style.TRUTH_COLOUR)
    ax_f.set_xlabel("velocity [rad/s]")
    ax_f.set_ylabel("fitted friction P(v) [N m]")
    print(f"wrote {style.save(fig, png_path.with_suffix(''))}")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    plot_identification(*sys.argv[1:])
