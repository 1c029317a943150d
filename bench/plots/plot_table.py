#!/usr/bin/env python3
"""Figures of a results table (stobench/table/v2), rendered from the JSON alone.

Usage: plot_table.py TABLE.json [OUT_DIR]
  <study>_errors.{png,pdf}       median RMS velocity and position error after convergence per
                                 estimator (5-95 % band shaded): against the swept parameter, in one
                                 panel per value of a second swept parameter if there is one
  <study>_convergence.{png,pdf}  median velocity convergence time (5-95 % band) and the fraction of
                                 runs that converged, per estimator: against the swept parameter(s)
                                 as above, or one line per estimator without a sweep
  <study>_trace_g<G>_r<R>.{png,pdf}  of every trace the study kept (traces/ beside the table):
                                 estimates and errors against time (plot_traces.py)
  <study>_seeds.{png,pdf}        box plots over seeds of the errors after convergence per estimator
                                 (plot_seeds.py)
  figures.md                     one caption per figure, and why a figure is not drawn (a figure
                                 that would carry no information is left out)
Axis names and units come from the scenario in the table (its sweep's "label" and "unit", its
"units"; docs/scenario.md); colours and sizes from figure_style.py.
"""
import json
import math
import sys
from pathlib import Path

import figure_style as style
import plot_seeds
import plot_traces


def value(summary, field):
    v = summary.get(field)
    return math.nan if v is None else v


def quantiles(row, block, field):
    s = row[block][field]
    return value(s, "median"), value(s, "q05"), value(s, "q95")



def sweep_layout(table):
    """(x axis, facet axis or None) as (path, name, unit); NotDrawn if the sweep has no such layout."""
    axes = style.sweep_axes(table)
    if not axes:
        return None, None
    if len(axes) > 2:
        raise style.NotDrawn(f"the sweep has {len(axes)} parameters; a figure shows one, or two as panels")
    counts = [len({r["parameters"][axis[0]] for r in table["rows"]}) for axis in axes]
    if len(axes) == 2 and counts[1] > counts[0]:
        axes.reverse()  # the axis with more values runs along x, the other one names the panels
    return axes[0], (axes[1] if len(axes) == 2 else None)


def axis_values(table, path):
    """The values of a sweep axis: numbers in increasing order, categories (strings: a friction law,
    a discretization) in the order the scenario lists them, which is the rows' order."""
    values = list(dict.fromkeys(r["parameters"][path] for r in table["rows"]))
    return values if style.is_categorical(values) else sorted(values)


def facet_values(table, facet):
    return axis_values(table, facet[0]) if facet else [None]


def draw_sweep(table, panels, title, stem):
    """One row of panels per (y label, row -> (median, q05, q95), log y) of PANELS, one column per
    value of the facet axis; x is the swept parameter. Returns the PNG path."""
    (x_path, x_name, x_unit), facet = sweep_layout(table)
    columns = facet_values(table, facet)
    styles = style.estimator_styles(table)
    xs = axis_values(table, x_path)
    # Category names need the page's width to stand side by side.
    width = style.PAGE if facet or len(panels) > 1 or style.is_categorical(xs) else style.COLUMN
    fig, axes, legend_ax = style.figure_with_legend(width,
                                                    1.9 * (len(panels) if facet else 1) + 0.9,
                                                    len(panels) if facet else 1,
                                                    len(columns) if facet else len(panels))
    grid = axes if facet else axes.T  # grid[panel][column]
    # A categorical axis puts its categories at 0, 1, 2, ... in the scenario's order, named by ticks.
    x_of = {v: i for i, v in enumerate(xs)}.__getitem__ if style.is_categorical(xs) else (lambda v: v)
    for p, (y_label, get, log_y) in enumerate(panels):
        for c, facet_value in enumerate(columns):
            ax = grid[p][c]
            drawn = []
            for label, kw in styles.items():
                mine = sorted((r for r in table["rows"] if r["estimator"] == label and
                               (facet is None or r["parameters"][facet[0]] == facet_value)),
                              key=lambda r: x_of(r["parameters"][x_path]))
                x = [x_of(r["parameters"][x_path]) for r in mine]
                med, lo, hi = zip(*(get(r) for r in mine))
                drawn += style.finite(med)
                ax.plot(x, med, label=label, **kw)
                ax.fill_between(x, lo, hi, color=kw["color"], alpha=0.12, linewidth=0)
            if style.is_categorical(xs):
                ax.set_xticks(range(len(xs)), xs)
            elif style.spans_decades(xs):
                ax.set_xscale("log")
            if not drawn:
                style.note_none_converged(ax)
            elif log_y:
                ax.set_yscale("log")
            if facet:
                ax.set_title(style.sweep_value(facet[1], facet_value, facet[2]))
            if c == 0:
                ax.set_ylabel(y_label)
            if p == len(panels) - 1 or not facet:
                ax.set_xlabel(style.with_unit(x_name, x_unit))
    style.legend_below(legend_ax, grid[0][0], columns=5 if width == style.PAGE else 3)
    fig.suptitle(title)
    return style.save(fig, stem)


def error_panels(table):
    unit = style.position_unit(table)
    return [(style.with_unit("RMS velocity error", unit and f"{unit}/s"),
             lambda r: quantiles(r, "velocity", "rms_after_convergence"), True),
            (style.with_unit("RMS position error", unit), lambda r: quantiles(r, "position", "rms_after_convergence"),
             True)]


def plot_errors(table, out):
    if not style.sweep_axes(table):
        raise style.NotDrawn("no sweep: the errors are in the table, one line per estimator")
    if not any(math.isfinite(quantiles(r, "velocity", "rms_after_convergence")[0]) for r in table["rows"]):
        raise style.NotDrawn("no estimator converged at any grid point, so no error after convergence exists")
    path = draw_sweep(table, error_panels(table), f"{table['study']}: error after convergence",
                      out / f"{table['study']}_errors")
    return path, ("Median RMS velocity and position error after convergence over "
                  f"{table['seeds']['count']} seed(s), 5-95 % band shaded; a gap is a grid point where the "
                  "estimator did not converge.")


def converged_percent(row):
    return (100 * row["converged_fraction"],) * 3


def convergence_times(row):
    return quantiles(row, "velocity", "convergence_time")


def plot_convergence(table, out):
    rows = table["rows"]
    times = [t for r in rows for t in style.finite(convergence_times(r))]
    bands = {r["velocity_band"] for r in rows}  # the bands the rows were judged by, the default one too
    unit = style.position_unit(table)
    band = (f"{bands.pop():g}" + (f" {unit}/s" if unit else "")) if len(bands) == 1 else "its grid point"
    if times and max(times) == 0 and all(r["converged_fraction"] == 1 for r in rows):
        raise style.NotDrawn("every estimator converged at t = 0 in every run (its velocity error started inside "
                       f"the band of {band}): convergence times do not separate the estimators here")
    if not times:
        raise style.NotDrawn("no estimator converged in any run")
    stem = out / f"{table['study']}_convergence"
    caption = (f"Median velocity convergence time (the last entry into the band of {band} for good) over "
               f"{table['seeds']['count']} seed(s), 5-95 % band, and the percentage of runs that converged.")
    log_t = style.spans_decades(times)
    if style.sweep_axes(table):
        panels = [("convergence time [s]", convergence_times, log_t)]
        if all(r["converged_fraction"] == 1 for r in rows):
            caption += " Every run converged."
        else:
            panels.append(("runs converged [%]", converged_percent, False))
        return draw_sweep(table, panels, f"{table['study']}: velocity convergence", stem), caption
    styles = style.estimator_styles(table)
    fig, ax = style.figure(style.COLUMN, 0.9 + 0.17 * len(rows))
    for i, r in enumerate(rows):
        med, lo, hi = convergence_times(r)
        kw = styles[r["estimator"]]
        if math.isfinite(med):
            ax.errorbar([med], [i], xerr=[[med - lo], [hi - med]], color=kw["color"], fmt="none", capsize=2)
            ax.plot([med], [i], color=kw["color"], marker=kw["marker"], linestyle="none", label=r["estimator"])
    ax.set_yticks(range(len(rows)), [r["estimator"] + ("" if r["converged_fraction"] == 1 else
                                                        f" ({100 * r['converged_fraction']:.0f} % conv.)")
                                      for r in rows])
    ax.invert_yaxis()
    if log_t:
        ax.set_xscale("log")
    ax.set_xlabel("velocity convergence time [s]")
    ax.grid(False, axis="y")
    fig.suptitle(f"{table['study']}: velocity convergence")
    return style.save(fig, stem), caption + " A percentage after a name: below 100 % of the runs converged."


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
    render(table, Path(sys.argv[2]) if len(sys.argv) == 3 else table_path.parent)


def render(table, out, traces_dir=None):
    """Draws every figure of TABLE (and of the traces in TRACES_DIR, by default OUT/traces) into OUT and
    writes OUT/figures.md; returns its lines."""
    lines = [f"# Figures of {table['study']}", ""]
    for name, plot in (("errors", plot_errors), ("convergence", plot_convergence), ("seeds", plot_seeds.plot_seeds)):
        try:
            path, caption = plot(table, out)
            print(f"  wrote {path}")
            lines.append(f"- `{path.name}` (and `.pdf`): {caption}")
        except style.NotDrawn as why:
            for stale in (out / f"{table['study']}_{name}.png", out / f"{table['study']}_{name}.pdf"):
                stale.unlink(missing_ok=True)
            lines.append(f"- no {name} figure: {why}.")
    for stale in out.glob(f"{table['study']}_trace_g*_r*.*"):
        stale.unlink()
    traces = plot_traces.plot_traces(table, traces_dir or out / "traces", out)
    for path, caption in traces:
        if isinstance(caption, style.NotDrawn):
            lines.append(f"- no trace figure of `{path}`: {caption}.")
        else:
            print(f"  wrote {path}")
            lines.append(f"- `{path.name}` (and `.pdf`): {caption}")
    if not traces:
        lines.append("- no trace figure: the study keeps no time series (its scenario's \"traces\" names no cell; "
                     "docs/scenario.md).")
    (out / "figures.md").write_text("\n".join(lines) + "\n")
    return lines


if __name__ == "__main__":
    main()
