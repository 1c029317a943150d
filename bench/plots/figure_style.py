"""The one look of every published figure: sizes for a two-column paper, fonts, the colour and marker
of each estimator, axis names and units from a table's scenario, and how a figure is saved.

Every script in bench/plots draws through this module, so an estimator has the same colour in every
figure of the project and every figure is written as PNG (for the README) and PDF (for a paper).

Sizes: a figure is one column wide (COLUMN = 3.5 in) or two (PAGE = 7 in), drawn at those sizes
with 8 pt text, so it is included at 100 % and its text stays 8 pt (7 pt ticks and legends) in print.

Colours: Paul Tol's "muted" scheme (colour-blind safe, https://personal.sron.nl/~pault/) plus black,
one per estimator kind, with a marker per kind as a second cue. An estimator's kind is its registry
name, and for the super-twisting observer its discretization; labels of one kind in one figure
(rule gains, paper gains, tuned gains) share the colour and marker and differ in line style, the
first filled, the others open.
"""
import csv
import math
import sys

import matplotlib
import matplotlib.ticker
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLUMN = 3.5  # [in] one column of a two-column paper
PAGE = 7.0  # [in] both columns

plt.rcParams.update({
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "legend.fontsize": 7,
    "figure.titlesize": 8,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.formatter.limits": (-3, 4),
    "pdf.fonttype": 42,  # TrueType in the PDF: editable text, accepted by publishers
    "svg.hashsalt": "stobench",
})

# (colour, marker) of each estimator kind.
ESTIMATOR_STYLE = {
    "super_twisting": ("#332288", "o"),
    "super_twisting_semi_implicit": ("#88CCEE", "s"),
    "super_twisting_implicit": ("#44AA99", "D"),
    "levant": ("#117733", "^"),
    "luenberger": ("#999933", "v"),
    "high_gain": ("#DDCC77", "<"),
    "ekf": ("#CC6677", ">"),
    "ekf_friction": ("#882255", "p"),
    "kalman": ("#AA4499", "h"),
    "kalman_ca": ("#000000", "X"),
}
UNKNOWN_STYLE = ("#DDDDDD", "*")
VARIANT_LINES = ("-", "--", ":", "-.")
TRUTH_COLOUR = "#000000"
REFERENCE_COLOUR = "#777777"

# The discretization names of the discretization study, as estimator kinds.
DISCRETIZATION_KIND = {
    "explicit_euler": "super_twisting",
    "semi_implicit": "super_twisting_semi_implicit",
    "implicit": "super_twisting_implicit",
}


def read_trace_window(path, t0, t1, program):
    """The columns of a columnar trace CSV over t0 <= t <= t1; exits naming program and path when
    the window holds no sample."""
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if t0 <= float(r["t"]) <= t1]
    if not rows:
        sys.exit(f"{program}: {path} has no sample in [{t0}, {t1}] s")
    return {name: [float(r[name]) for r in rows] for name in rows[0]}


def estimator_kind(spec):
    """The kind of an estimator entry of a scenario ({"name", "params", ...})."""
    discretization = spec.get("params", {}).get("discretization")
    if spec["name"] == "super_twisting" and discretization in ("semi_implicit", "implicit"):
        return f"super_twisting_{discretization}"
    return spec["name"]


def estimator_styles(table):
    """{label: matplotlib keyword arguments} for every estimator of a table, in scenario order."""
    styles, seen = {}, {}
    for spec in table["scenario"]["estimators"]:
        kind = estimator_kind(spec)
        colour, marker = ESTIMATOR_STYLE.get(kind, UNKNOWN_STYLE)
        variant = seen.get(kind, 0)
        seen[kind] = variant + 1
        styles[spec.get("label", spec["name"])] = {
            "color": colour, "marker": marker, "linestyle": VARIANT_LINES[variant % len(VARIANT_LINES)],
            "markerfacecolor": colour if variant == 0 else "white"}
    return styles


class NotDrawn(Exception):
    """A figure that would carry no information: not drawn, and the message says why, for figures.md."""


def kind_style(kind):
    colour, marker = ESTIMATOR_STYLE.get(kind, UNKNOWN_STYLE)
    return {"color": colour, "marker": marker}


def sweep_axes(table):
    """[(path, name, unit or None)] of the table's sweep, in grid order (the scenario's order).

    The name and unit come from the scenario's sweep entry ({"label": ..., "unit": ...}, see
    docs/scenario.md); a sweep entry without a label is named by its path.
    """
    axes = []
    for path, spec in table["scenario"].get("sweep", {}).items():
        meta = spec if isinstance(spec, dict) else {}
        axes.append((path, meta.get("label", path), meta.get("unit")))
    return axes


def is_categorical(values):
    """True for a sweep axis of strings (a friction law, a discretization: docs/scenario.md)."""
    return any(isinstance(v, str) for v in values)


def sweep_value(name, value, unit):
    """"NAME = VALUE UNIT" for a grid point's value of a sweep axis: a number to 3 digits, a category as named."""
    text = value if isinstance(value, str) else f"{value:.3g}"
    return f"{name} = {text}" + (f" {unit}" if unit else "")


def note_none_converged(ax):
    """A panel with nothing to draw says why in its middle."""
    ax.text(0.5, 0.5, "no estimator converged", transform=ax.transAxes, ha="center", va="center",
            color=REFERENCE_COLOUR)


def position_unit(table):
    """The plant's position unit, from the scenario's "units" (docs/scenario.md); None if not given."""
    return table["scenario"].get("units", {}).get("position")


def with_unit(name, unit):
    return f"{name} [{unit}]" if unit else name


def spans_decades(values):
    """True if positive values span more than a factor of 10: worth a log axis."""
    positive = [v for v in values if v > 0]
    return len(positive) == len(values) and len(values) > 1 and max(positive) / min(positive) > 10


def plain_log_axis(axis):
    """A log axis of a range under a few decades, ticked at 1, 2 and 5 per decade in plain numbers."""
    axis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1, 2, 5)))
    axis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def finite(values):
    return [v for v in values if v is not None and math.isfinite(v)]


def figure(width, height, **kwargs):
    """A figure whose constrained layout keeps every label inside it and apart from the others."""
    return plt.subplots(figsize=(width, height), layout="constrained", **kwargs)


def figure_with_legend(width, height, rows, columns):
    """A ROWS x COLUMNS grid of axes (sharing x per column) and a row below it for one legend."""
    fig = plt.figure(figsize=(width, height), layout="constrained")
    grid = fig.add_gridspec(rows + 1, columns, height_ratios=[1] * rows + [0.05])
    axes = [[None] * columns for _ in range(rows)]
    for r in range(rows):
        for c in range(columns):
            axes[r][c] = fig.add_subplot(grid[r, c], sharex=axes[0][c] if r else None)
    legend_ax = fig.add_subplot(grid[rows, :])
    legend_ax.axis("off")
    return fig, np.array(axes), legend_ax


def legend_below(legend_ax, source_ax, columns=5):
    """The legend of SOURCE_AX's lines in the legend row of figure_with_legend."""
    handles, labels = source_ax.get_legend_handles_labels()
    legend_ax.legend(handles, labels, loc="upper center", ncols=min(columns, len(labels)), frameon=False)


def save(fig, stem):
    """Writes STEM.png (200 dpi) and STEM.pdf; identical files on every rerun. Returns the PNG path."""
    png = stem.with_suffix(".png")
    stem.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=200, metadata={"Software": None})
    fig.savefig(stem.with_suffix(".pdf"), metadata={"Creator": None, "Producer": None, "CreationDate": None})
    plt.close(fig)
    return png
