#!/usr/bin/env python3
"""Rule gains against tuned gains, per estimator, rendered from a study's table and its gains files.

Usage: plot_tuned_gains.py TABLE.json GAINS_DIR [OUT_DIR]
  An estimator labelled L in the table is paired with the one labelled L_tuned (tuned by
  `stobench tune`, its file GAINS_DIR/L_tuned.gains.json). Writes, next to the table by default:
  <study>_rule_vs_tuned.png  median RMS velocity error after convergence (5-95 % bars) and median
                             convergence time, rule against tuned, per estimator
  summary.md                 the same numbers, the tuned parameters and the tuner's held-out
                             objective, one row per estimator
Nothing is computed here that the JSON does not hold: the figure and the summary only render it.
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PNG_METADATA = {"Software": None}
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
    names = [p[0] for p in found]
    fig, axes = plt.subplots(2, 1, figsize=(max(8, 0.9 * len(names) + 2), 7.5), sharex=True)
    width = 0.38
    for ax, (block, field, label) in zip(axes, (("velocity", "rms_after_convergence", "RMS |e2| after convergence [rad/s]"),
                                                ("velocity", "convergence_time", "convergence time of |e2| [s]"))):
        for k, (which, color) in enumerate(((1, "tab:gray"), (2, "tab:blue"))):
            xs, ys, lo, hi, missing = [], [], [], [], []
            for i, p in enumerate(found):
                row = p[which]
                x = i + (k - 0.5) * width
                y = median(row, block, field)
                if y != y:
                    missing.append(x)
                    continue
                q05, q95 = quantiles(row, block, field)
                xs.append(x)
                ys.append(y)
                lo.append(max(0.0, y - q05))
                hi.append(max(0.0, q95 - y))
            ax.bar(xs, ys, width, yerr=[lo, hi], color=color, capsize=2,
                   label="rule" if which == 1 else "tuned (held-out seeds)")
            for x in missing:
                ax.text(x, 0.02, "not\nconverged", transform=ax.get_xaxis_transform(), ha="center", va="bottom",
                        fontsize=6, color=color, rotation=90)
        for i, p in enumerate(found):
            for k, which in enumerate((1, 2)):
                frac = p[which]["converged_fraction"]
                if 0 < frac < 1:
                    ax.text(i + (k - 0.5) * width, 1.0, f"{frac:.0%}", transform=ax.get_xaxis_transform(),
                            ha="center", va="bottom", fontsize=6)
        if block == "velocity" and field == "rms_after_convergence":
            ax.set_yscale("log")
        ax.set_ylabel(label)
        ax.grid(True, axis="y", which="both", alpha=0.3)
    axes[0].legend(fontsize=8)
    axes[1].set_xlim(-0.6, len(names) - 0.4)  # room for the labels of missing bars at both ends
    axes[1].set_xticks(range(len(names)))
    axes[1].set_xticklabels(names, rotation=30, ha="right", fontsize=8)
    fig.suptitle(f"{table['study']}: every estimator at its tuning rule and at tuned gains "
                 f"(medians over {table['seeds']['count']} seeds, 5-95 % bars)", fontsize=10)
    fig.tight_layout()
    path = out / f"{table['study']}_rule_vs_tuned.png"
    fig.savefig(path, dpi=110, metadata=PNG_METADATA)
    plt.close(fig)
    return path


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
