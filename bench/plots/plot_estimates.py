#!/usr/bin/env python3
"""The estimators of `stobench estimate` on a recorded log: their velocity estimates against the
reference velocity over a window, and the friction the super-twisting observer and the EKF with a
friction state estimate, against the identified Coulomb friction.

Usage: plot_estimates.py SUMMARY.json OUT_STEM T0 T1 [POSITION_UNIT]

SUMMARY.json is the summary `estimate` writes, its traces beside it (they need the reference
velocity: a log's qdot column or --reference zero_phase). The friction estimate of an observer is
−J ξ̂, its estimate ξ̂ of the acceleration its model leaves out (the trace's xi_hat) times the
model's inertia; with the model of an identification (J and the viscous term known, the offset a
known force), what it leaves out is the Coulomb force Fc sign(q̇), drawn at the reference velocity.
"""
import json
import sys
from pathlib import Path

import figure_style as style


def plot_estimates(summary_path, out_stem, t0, t1, unit="m"):
    summary_path = Path(summary_path)
    summary = json.loads(summary_path.read_text())
    if summary["reference"]["kind"] == "none":
        sys.exit(f"plot_estimates: {summary_path} has no reference velocity (estimate --reference zero_phase)")
    styles = style.estimator_styles(summary)
    plant = summary["scenario"]["plant"]
    inertia, coulomb = plant["mass"], plant["friction"]["coulomb"]
    fig, (ax_v, ax_f) = style.figure(style.PAGE, 4.6, nrows=2, sharex=True)
    reference = None
    for e in summary["estimators"]:
        trace = style.read_trace_window(summary_path.with_name(e["trace"]), t0, t1, "plot_estimates")
        if reference is None:
            reference = trace
            ax_v.plot(trace["t"], trace["qdot_reference"], color=style.REFERENCE_COLOUR, lw=2.5,
                      label="reference (zero phase)")
        s = dict(styles[e["label"]], marker=None, lw=0.8)
        ax_v.plot(trace["t"], trace["qdot_hat"], label=e["label"], **s)
        if "xi_hat" in trace:
            ax_f.plot(trace["t"], [-inertia * x for x in trace["xi_hat"]], label=e["label"], **s)
    sign = [(v > 0) - (v < 0) for v in reference["qdot_reference"]]
    ax_f.plot(reference["t"], [coulomb * s for s in sign], color=style.TRUTH_COLOUR, lw=1.2,
              label=f"identified Fc sign(v), Fc = {coulomb:.3g}")
    ax_v.set_ylabel(style.with_unit("velocity", f"{unit}/s"))
    ax_v.legend(loc="upper right", ncols=3)
    ax_f.set_ylabel("friction estimate −J ξ̂ [N]")
    ax_f.set_xlabel("t [s]")
    ax_f.legend(loc="upper right")
    print(f"wrote {style.save(fig, Path(out_stem))}")


if __name__ == "__main__":
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    plot_estimates(sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), *sys.argv[5:])
