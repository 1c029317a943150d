#!/usr/bin/env python3
"""How the main metrics spread over a study's seeds: box plots of the per-seed values a table lists.

Usage: plot_seeds.py TABLE.json [OUT_DIR]
  <study>_seeds.{png,pdf}  per estimator, a box of its per-seed RMS velocity and position errors after
                           convergence ("values" of the table's rows: one per seed), at up to three grid
                           points (the first, middle and last of the sweep)
plot_table.py draws it with the table's other figures, or says in figures.md why it is not drawn (one seed;
every seed giving the same value; a table without per-seed values).
"""
import json
import sys
from pathlib import Path

import matplotlib.ticker

import figure_style as style

METRICS = (("velocity", "RMS velocity error", "/s"), ("position", "RMS position error", ""))



def shown_grid_points(table):
    """The grid points with a panel: every one of up to three, else the first, middle and last."""
    points = sorted({r["grid_index"] for r in table["rows"]})
    return points if len(points) <= 3 else [points[0], points[len(points) // 2], points[-1]]


def per_seed(row, block):
    """The finite per-seed values of a row's RMS error after convergence; None if the table lists none."""
    values = row[block]["rms_after_convergence"].get("values")
    return None if values is None else [v for v in values if v is not None]


def panel_title(table, g):
    row = next(r for r in table["rows"] if r["grid_index"] == g)
    parts = [style.sweep_value(name, row["parameters"][path], unit) for path, name, unit in style.sweep_axes(table)]
    return ", ".join(parts) if parts else None


def plot_seeds(table, out):
    seeds = table["seeds"]["count"]
    if seeds < 2:
        raise style.NotDrawn("one seed per grid point: there is no spread over seeds to show")
    rows = [r for r in table["rows"] if r["grid_index"] in shown_grid_points(table)]
    if any(per_seed(r, block) is None for r in rows for block, _, _ in METRICS):
        raise style.NotDrawn("the table lists no per-seed values (written before they were listed): run the study "
                             "again")
    if all(len(set(per_seed(r, block))) <= 1 for r in rows for block, _, _ in METRICS):
        raise style.NotDrawn(f"every seed gives the same error after convergence (or none converged) at every grid "
                             f"point shown: the {seeds} runs do not differ")
    styles = style.estimator_styles(table)
    labels = list(styles)
    points = shown_grid_points(table)
    unit = style.position_unit(table)
    fig = style.plt.figure(figsize=(style.PAGE, 0.8 + (0.3 + 0.16 * len(labels)) * len(points)), layout="constrained")
    # A row of panels per grid point, under its own title.
    rows_of_panels = fig.subfigures(len(points), 1, squeeze=False)[:, 0]
    axes = [panel_row.subplots(1, 2, sharey=True) for panel_row in rows_of_panels]
    for p, g in enumerate(points):
        if panel_title(table, g):
            rows_of_panels[p].suptitle(panel_title(table, g))
        for c, (block, name, per) in enumerate(METRICS):
            ax = axes[p][c]
            if p == len(points) - 1:
                ax.set_xlabel(style.with_unit(name, unit and f"{unit}{per}"))
            mine = {r["estimator"]: per_seed(r, block) for r in table["rows"] if r["grid_index"] == g}
            data = [(i, mine[label], styles[label]["color"]) for i, label in enumerate(labels) if mine.get(label)]
            if not data:
                style.note_none_converged(ax)
                continue
            boxes = ax.boxplot([d[1] for d in data], positions=[d[0] for d in data], vert=False, widths=0.6,
                               patch_artist=True, medianprops={"color": "black"}, flierprops={"markersize": 2})
            for box, (_, _, colour) in zip(boxes["boxes"], data):
                box.set_facecolor(colour)
                box.set_alpha(0.6)
            if style.spans_decades([v for d in data for v in d[1]]):  # else a linear axis shows the spread
                ax.set_xscale("log")
                ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            else:
                ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(4))
            ax.grid(False, axis="y")
    converged = {r["estimator"] for r in rows for b, _, _ in METRICS if per_seed(r, b)}
    for row_axes in axes:
        row_axes[0].set_yticks(range(len(labels)), [label + ("" if label in converged else " (none converged)")
                                                    for label in labels])
        row_axes[0].invert_yaxis()  # the scenario's first estimator on top
    fig.suptitle(f"{table['study']}: errors after convergence over {seeds} seeds")
    caption = (f"Per estimator, the RMS velocity and position errors after convergence of each of the {seeds} "
               "seeds (box: quartiles and median; whiskers: 1.5 interquartile ranges; points beyond them), over "
               "the runs that converged; an axis is logarithmic where the errors span more than a decade")
    if len(points) < len({r["grid_index"] for r in table["rows"]}):
        caption += "; at the first, middle and last grid points of the sweep"
    return style.save(fig, out / f"{table['study']}_seeds"), caption + "."


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    table_path = Path(sys.argv[1])
    table = json.loads(table_path.read_text())
    try:
        print(plot_seeds(table, Path(sys.argv[2]) if len(sys.argv) == 3 else table_path.parent)[0])
    except style.NotDrawn as why:
        print(f"not drawn: {why}")


if __name__ == "__main__":
    main()
