#!/usr/bin/env python3
"""Figures of a results table (stobench/table/v2), rendered from the JSON alone.

Usage: plot_table.py TABLE.json [OUT_DIR]
  <study>_errors.png       with one swept parameter: median velocity and position error after
                           convergence against it, per estimator (5-95 % band shaded)
  <study>_convergence.png  convergence time per estimator: median with the 5 % and 95 % quantiles,
                           per grid point
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PNG_METADATA = {"Software": None}


def value(summary, field):
    v = summary.get(field)
    return float("nan") if v is None else v


def plot_errors(table, out):
    rows = table["rows"]
    keys = sorted({k for r in rows for k in r["parameters"]})
    if len(keys) != 1:
        return None
    key = keys[0]
    estimators = list(dict.fromkeys(r["estimator"] for r in rows))
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, block, label in ((axes[0], "velocity", "RMS |e2| after convergence"),
                             (axes[1], "position", "RMS |e1| after convergence")):
        for name in estimators:
            mine = sorted((r for r in rows if r["estimator"] == name), key=lambda r: r["parameters"][key])
            x = [r["parameters"][key] for r in mine]
            s = [r[block]["rms_after_convergence"] for r in mine]
            line, = ax.plot(x, [value(v, "median") for v in s], "o-", label=name, markersize=3)
            ax.fill_between(x, [value(v, "q05") for v in s], [value(v, "q95") for v in s], color=line.get_color(),
                            alpha=0.15)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(key)
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{table['study']}: error after convergence (median, 5-95 % band; gaps: not converged)")
    fig.tight_layout()
    path = out / f"{table['study']}_errors.png"
    fig.savefig(path, dpi=110, metadata=PNG_METADATA)
    plt.close(fig)
    return path


def plot_convergence(table, out):
    rows = table["rows"]
    labels = [r["estimator"] + (f" @{r['grid_index']}" if table["grid_size"] > 1 else "") for r in rows]
    t = [r["velocity"]["convergence_time"] for r in rows]
    med = [value(s, "median") for s in t]
    lo = [m - value(s, "q05") for m, s in zip(med, t)]
    hi = [value(s, "q95") - m for m, s in zip(med, t)]
    fig, ax = plt.subplots(figsize=(max(6, 0.35 * len(rows)), 4.2))
    ax.errorbar(range(len(rows)), med, yerr=[lo, hi], fmt="o", capsize=3)
    for i, r in enumerate(rows):
        ax.annotate(f"{100 * r['converged_fraction']:.0f}%", (i, 0), xytext=(0, -14), textcoords="offset points",
                    ha="center", fontsize=6, xycoords=("data", "axes fraction"))
    ax.set_xticks(range(len(rows)), labels, rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("velocity convergence time [s]")
    ax.set_title(f"{table['study']}: convergence time (median, 5 % and 95 %; % converged below)")
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    path = out / f"{table['study']}_convergence.png"
    fig.savefig(path, dpi=110, metadata=PNG_METADATA)
    plt.close(fig)
    return path


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    table_path = Path(sys.argv[1])
    try:
        table = json.loads(table_path.read_text())
        if table.get("schema") != "stobench/table/v2":
            raise ValueError(f"expected schema stobench/table/v2, got {table.get('schema')!r}")
    except (OSError, ValueError) as e:
        sys.exit(f"plot_table: {table_path}: {e}")
    out = Path(sys.argv[2]) if len(sys.argv) == 3 else table_path.parent
    for path in (plot_errors(table, out), plot_convergence(table, out)):
        if path:
            print(f"  wrote {path}")


if __name__ == "__main__":
    main()
