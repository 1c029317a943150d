#!/usr/bin/env python3
"""Rule gains against tuned gains, per estimator, rendered from a study's table and its gains files.

Usage: plot_tuned_gains.py TABLE.json GAINS_DIR [OUT_DIR]
  An estimator labelled L in the table is paired with the one labelled L_tuned (tuned by
  `stobench tune`, its file GAINS_DIR/L_tuned.gains.json). Writes, next to the table by default:
  <study>_rule_vs_tuned.{png,pdf}  median RMS velocity error after convergence (5-95 % bars) and median
                             convergence time, rule against tuned, per estimator
  summary.md                 the same numbers, the tuned parameters and the tuner's held-out
                             objective, one row per estimator
Nothing is computed here that the JSON does not hold: the figure and the summary only render it.
"""
import json
import sys
from pathlib import Path

from matplotlib.patches import Patch

import figure_style as style

SUFFIX = "_tuned"


def median(row, block, field):
    v = row[block][field]["median"]
    return float("nan") if v is None else v


def quantiles(row, block, field):
    s = row[block][field]
    return (float("nan") if s["q05"] is None else s["q05"]), (float("nan") if s["q95"] is None else s["q95"])


def pairs(table):
    rows = {r["estimator"]: r for r in table["rows"]}
    out = []
    for label, row in rows.items():
        if label.endswith(SUFFIX) or label + SUFFIX not in rows:
            continue
        out.append((label, row, rows[label + SUFFIX]))
    return out


def fmt(v, digits=3):
    return "–" if v != v else f"{v:.{digits}g}"


def plot(table, found, out):
    """Two panels side by side, one line of bars per estimator (its name on the left, readable)."""
    colours = style.estimator_styles(table)
    fig, axes = style.figure(style.PAGE, 0.9 + 0.26 * len(found), ncols=2, sharey=True)
    height = 0.38
    for ax, (block, field, label) in zip(axes, (("velocity", "rms_after_convergence", "RMS velocity error [rad/s]"),
                                                ("velocity", "convergence_time", "velocity convergence time [s]"))):
        for k, (which, look) in enumerate(((1, {"alpha": 0.45, "hatch": "////"}), (2, {}))):
            ys, xs, lo, hi, bar_colours = [], [], [], [], []
            for i, p in enumerate(found):
                row = p[which]
                y = i + (k - 0.5) * height
                x = median(row, block, field)
                frac = row["converged_fraction"]
                note = "not converged" if x != x else (f"{frac:.0%} converged" if frac < 1 else "")
                if note:
                    ax.text(0.01, y, note, transform=ax.get_yaxis_transform(), va="center", fontsize=5.5)
                if x != x:
                    continue
                q05, q95 = quantiles(row, block, field)
                ys.append(y)
                xs.append(x)
                lo.append(max(0.0, x - q05))
                hi.append(max(0.0, q95 - x))
                bar_colours.append(colours[p[0]]["color"])
            ax.barh(ys, xs, height, xerr=[lo, hi], color=bar_colours, edgecolor="white", linewidth=0.3, capsize=1.5,
                    error_kw={"elinewidth": 0.6}, **look)
        if field == "rms_after_convergence":
            ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.grid(True, axis="x", which="both")
        ax.grid(False, axis="y")
    axes[0].set_yticks(range(len(found)), [p[0] for p in found])
    axes[0].invert_yaxis()
    axes[1].legend(handles=[Patch(facecolor=style.REFERENCE_COLOUR, alpha=0.45, hatch="////", label="rule gains"),
                            Patch(facecolor=style.REFERENCE_COLOUR, label="tuned gains")], loc="lower right")
    fig.suptitle(f"{table['study']}: rule against tuned gains, on seeds the tuner did not see "
                 f"(medians over {table['seeds']['count']} seeds, 5-95 % bars)")
    return style.save(fig, out / f"{table['study']}_rule_vs_tuned")


def summary(table, found, gains_dir, out):
    lines = [f"# {table['study']}: rule gains against tuned gains", "",
             f"Study rows: medians over {table['seeds']['count']} seeds (base {table['seeds']['base']}), none of which "
             "the tuner saw. Held-out J: the tuning objective on the tuner's own test seeds, at its start point and "
             "at the tuned point. RMS e2 and t_conv are of the velocity error, after its convergence into the band.",
             "",
             "| estimator | tuned: start → tuned | held-out J: start → tuned | converged: rule / tuned "
             "| RMS e2: rule / tuned | t_conv [s]: rule / tuned |",
             "|---|---|---|---|---|---|"]
    for label, rule, tuned in found:
        g = json.loads((gains_dir / f"{label}{SUFFIX}.gains.json").read_text())
        params = ", ".join(f"{k} {fmt(g['start'][k])} → {fmt(g['tuned'][k])}" for k in g["tuned"])
        start = "rule" if isinstance(g.get("start_params"), dict) and "rule" in g["start_params"] else "given"
        held = f"{fmt(g['test']['start']['objective'])} ({start}) → {fmt(g['test']['tuned']['objective'])}"
        lines.append(f"| {label} | {params} | {held} | {rule['converged_fraction']:.0%} / {tuned['converged_fraction']:.0%} "
                     f"| {fmt(median(rule, 'velocity', 'rms_after_convergence'))} / "
                     f"{fmt(median(tuned, 'velocity', 'rms_after_convergence'))} "
                     f"| {fmt(median(rule, 'velocity', 'convergence_time'))} / "
                     f"{fmt(median(tuned, 'velocity', 'convergence_time'))} |")
    path = out / "summary.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def main(argv):
    if len(argv) not in (3, 4):
        sys.exit(__doc__)
    table_path = Path(argv[1])
    table = json.loads(table_path.read_text())
    out = Path(argv[3]) if len(argv) == 4 else table_path.parent
    found = pairs(table)
    if not found:
        sys.exit(f"{table_path}: no estimator L with a partner L{SUFFIX}")
    for path in (plot(table, found, out), summary(table, found, Path(argv[2]), out)):
        print(f"wrote {path}")


if __name__ == "__main__":
    main(sys.argv)
