#!/usr/bin/env python3
"""Every figure of bench/plots, rendered from the published files of results/ (and from small
synthetic tables for what results/ does not hold), is legible: checked from matplotlib's own layout.

Usage: figure_layout_test.py REPOSITORY_ROOT

For each figure, after the renderer has laid it out:
  - no two drawn labels (titles, axis labels, tick labels, legend entries, annotations) overlap:
    their window extents intersect by at most OVERLAP_PX in either direction;
  - no label reaches past the figure's edge by more than OVERLAP_PX;
  - every label is horizontal or vertical (a slanted label's box is not its outline, so it could not
    be checked, and slanted labels are what a figure falls back on when names do not fit);
  - in a panel that compares (two or more labelled series), the series are not all one constant;
  - no axis or panel is named by a JSON path (measurement.noise.std) instead of a name and unit.
And: a study whose estimators all converged at t = 0 gets no convergence figure, with the reason in
its figures.md; a sweep over two parameters gets faceted figures; a study's traces (the published ones,
or a synthetic one for the two-parameter sweep if results/ holds none) get their time-trace figure, and a trace whose estimates all
equal the truth gets none, with the reason in figures.md; a study whose seeds differ gets a box plot
over seeds, one with one seed or with seeds that all agree none, with the reason. The checker itself is run on a
figure made to fail, so a checker that sees nothing cannot pass.
"""
import copy
import json
import math
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

import matplotlib.text

# A dotted path such as measurement.noise.std, where a name and unit belong.
JSON_PATH = re.compile(r"\b[a-z_]+(\.[a-z_]+(\[\d+\])?)+\b")
# Half a pixel at the 100 dpi the layout is checked at: box edges that touch are not an overlap.
OVERLAP_PX = 0.5

ROOT = Path(sys.argv[1]).resolve() if len(sys.argv) == 2 else sys.exit(__doc__)
sys.path.insert(0, str(ROOT / "bench" / "plots"))
import figure_style  # noqa: E402
import plot_closed_loop  # noqa: E402
import plot_estimates  # noqa: E402
import plot_figures  # noqa: E402
import plot_identification  # noqa: E402
import plot_pareto  # noqa: E402
import plot_table  # noqa: E402
import plot_tuned_gains  # noqa: E402

failures = []
checked = []


def drawn_texts(fig):
    """The Text artists the renderer draws: visible, non-empty, and for ticks only the ticks in view."""
    hidden = set()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            every = {id(label) for tick in axis.get_major_ticks() + axis.get_minor_ticks()
                     for label in (tick.label1, tick.label2)}
            shown = {id(label) for tick in axis._update_ticks() if ax.axison
                     for label in (tick.label1, tick.label2) if label.get_visible()}
            hidden |= every - shown
            if not ax.axison:
                hidden |= {id(axis.label), id(axis.offsetText)}
    return [t for t in fig.findobj(matplotlib.text.Text)
            if t.get_visible() and t.get_text().strip() and id(t) not in hidden
            and (t.axes is None or t.axes.get_visible())]


def layout_problems(fig):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    problems = []
    boxes = [(t, t.get_window_extent(renderer)) for t in drawn_texts(fig)]
    width, height = fig.bbox.width, fig.bbox.height
    for t, b in boxes:
        if t.get_rotation() % 90:
            problems.append(f"slanted label {t.get_text()!r} ({t.get_rotation():g} degrees)")
        if b.x0 < -OVERLAP_PX or b.y0 < -OVERLAP_PX or b.x1 > width + OVERLAP_PX or b.y1 > height + OVERLAP_PX:
            problems.append(f"label {t.get_text()!r} is clipped by the figure edge ({b.bounds} in {width}x{height})")
    for i, (t, a) in enumerate(boxes):
        for u, b in boxes[i + 1:]:
            dx = min(a.x1, b.x1) - max(a.x0, b.x0)
            dy = min(a.y1, b.y1) - max(a.y0, b.y0)
            if dx > OVERLAP_PX and dy > OVERLAP_PX:
                problems.append(f"labels {t.get_text()!r} and {u.get_text()!r} overlap ({dx:.1f} x {dy:.1f} px)")
    for ax in fig.axes:
        for name in (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()):
            if JSON_PATH.search(name):
                problems.append(f"axis named by a JSON path: {name!r} (give the sweep axis a label and unit)")
        series = [line for line in ax.get_lines() if not line.get_label().startswith("_")]
        if len(series) < 2:
            continue
        for coordinate in (0, 1):
            values = [float(v) for line in series for v in line.get_data()[coordinate] if v == v]
            if values and max(values) == min(values):
                problems.append(f"panel {ax.get_title() or ax.get_ylabel()!r} compares {len(series)} series that are all "
                                f"{'xy'[coordinate]} = {values[0]:g}")
    return problems


def checking_save(fig, stem):
    """Checks the figure, then writes its PNG (the PDF has the same layout; it is left out for time)."""
    started = time.monotonic()
    problems = layout_problems(fig)
    checked.append(stem.name)
    failures.extend(f"{stem.name}: {p}" for p in problems)
    png = stem.with_suffix(".png")
    fig.savefig(png)
    figure_style.plt.close(fig)
    print(f"  checked {stem.name} in {time.monotonic() - started:.2f} s")
    return png


figure_style.save = checking_save


def expect(condition, message):
    if not condition:
        failures.append(message)


def check_the_checker():
    """A figure with two overlapping labels, a clipped title and constant series must be flagged."""
    fig, ax = figure_style.plt.subplots(figsize=(2, 2))
    ax.plot([0, 1], [1, 1], label="a")
    ax.plot([0, 1], [1, 1], label="b")
    ax.text(0.5, 0.5, "first label", transform=ax.transAxes)
    ax.text(0.5, 0.5, "second label", transform=ax.transAxes)
    ax.set_title("a title far too long for a figure two inches wide, so the edge clips it")
    problems = layout_problems(fig)
    figure_style.plt.close(fig)
    for fragment in ("'first label' and 'second label' overlap", "is clipped", "all y = 1"):
        expect(any(fragment in p for p in problems), f"the checker misses {fragment!r}: {problems}")


def two_parameter_table(base):
    """The noise study's table, with a second swept parameter whose values scale every error."""
    table = copy.deepcopy(base)
    table["study"] = "synthetic_two_parameters"
    table["scenario"]["sweep"]["sampling.delta"] = {"values": [1e-4, 1e-3], "label": "sampling interval",
                                                    "unit": "s"}
    rows = []
    for row in base["rows"]:
        for k, delta in enumerate((1e-4, 1e-3)):
            r = copy.deepcopy(row)
            r["parameters"]["sampling.delta"] = delta
            for block in ("velocity", "position"):
                for s in r[block]["rms_after_convergence"], r[block]["convergence_time"]:
                    for q in ("median", "q05", "q95"):
                        if s[q] is not None:
                            s[q] *= 1 + 4 * k
            rows.append(r)
    table["rows"] = rows
    return table


def with_per_seed_values(table, spread):
    """TABLE with the per-seed values a table of today lists: each seed's value the median times
    1 + SPREAD (k - 2) for seeds k = 0..4 (SPREAD = 0: every seed the same)."""
    table = copy.deepcopy(table)
    table["seeds"]["count"] = 5
    for r in table["rows"]:
        for block in ("velocity", "position"):
            for metric in ("rms_after_convergence", "convergence_time"):
                s = r[block][metric]
                s["values"] = [None if s["median"] is None else s["median"] * (1 + spread * (k - 2)) for k in range(5)]
    return table


def converged_at_once_table(base):
    table = copy.deepcopy(base)
    table["study"] = "synthetic_converged_at_once"
    for r in table["rows"]:
        r["converged_fraction"] = 1.0
        r["velocity"]["convergence_time"].update(median=0.0, q05=0.0, q95=0.0, mean=0.0, std=0.0)
    return table


def synthetic_estimates(work):
    """A summary of `stobench estimate` with three estimators' traces (the published one's traces hold the
    EMPS data and are not in results/): a reversal of a sine velocity, the estimates late by 2 to 6 ms."""
    names = ["super_twisting", "ekf_friction", "kalman"]
    summary = {"reference": {"kind": "zero_phase"},
               "scenario": {"plant": {"type": "mass_spring", "mass": 95.0, "friction": {"coulomb": 20.0}},
                            "estimators": [{"name": n} for n in names]},
               "estimators": [{"label": n, "trace": f"{n}_trace.csv"} for n in names]}
    for i, name in enumerate(names):
        rows = ["t,q,q_hat,qdot_hat,qdot_reference" + (",xi_hat" if name != "kalman" else "")]
        for k in range(1000):
            t = k * 1e-3
            v, late = 0.04 * math.cos(2 * math.pi * t), 0.04 * math.cos(2 * math.pi * (t - 0.002 * (i + 1)))
            xi = -(20.0 / 95.0) * math.tanh(late / 0.005)
            rows.append(f"{t},0,0,{late},{v}" + (f",{xi}" if name != "kalman" else ""))
        (work / f"{name}_trace.csv").write_text("\n".join(rows) + "\n")
    path = work / "summary.json"
    path.write_text(json.dumps(summary))
    return path


def synthetic_replay(work):
    """A summary of `stobench replay` with two models' traces (the published one's traces hold the EMPS data):
    a sine position, each model's simulation off by a small sine of its own."""
    runs = [{"label": label, "trace": f"{label}_trace.csv", "position_relative_error": 1e-4 * (i + 1),
             "velocity_relative_error": 2e-3 * (i + 1)} for i, label in enumerate(["published", "id"])]
    for i, run in enumerate(runs):
        rows = ["t,q,q_sim,qdot_reference,qdot_sim,u,u_sim"]
        for k in range(1000):
            t = k * 1e-3
            q, v, e = 0.1 * math.sin(2 * math.pi * t), 0.2 * math.pi * math.cos(2 * math.pi * t), 1e-6 * (i + 1)
            rows.append(f"{t},{q},{q + e * math.sin(6 * t)},{v},{v + 100 * e * math.cos(6 * t)},0,0")
        (work / run["trace"]).write_text("\n".join(rows) + "\n")
    path = work / "summary.json"
    path.write_text(json.dumps({"runs": runs}))
    return path


def synthetic_trace(table, directory, exact=False):
    """A trace of TABLE's study (bench/io/trace_csv.h's columns) in DIRECTORY: a sine velocity, and
    estimator i's error decaying from 1 at rate 10 (i + 1) to a floor of 1e-4 (i + 1); with EXACT, every
    estimate equals the truth."""
    labels = [e.get("label", e["name"]) for e in table["scenario"]["estimators"]]
    header = ["t", "q", "qdot"] + [f"{label}:{x}" for label in labels for x in ("q_hat", "qdot_hat")]
    rows = [",".join(header)]
    for k in range(400):
        t = k * 1.5 / 399
        q, v = math.sin(2 * t), 2 * math.cos(2 * t)
        row = [t, q, v]
        for i in range(len(labels)):
            e = 0.0 if exact else math.exp(-10 * (i + 1) * t) + 1e-4 * (i + 1) * (1.5 + math.sin(40 * t + i))
            row += [q + 0.1 * e, v - e]
        rows.append(",".join(repr(x) for x in row))
    directory.mkdir(parents=True)
    (directory / "g3_r0.csv").write_text("\n".join(rows) + "\n")
    (directory / "g3_r0.json").write_text(json.dumps({
        "grid_index": 3, "replicate": 0, "seed": 1, "stride": 30,
        "parameters": table["rows"][3 * len(labels)]["parameters"]}))
    return directory


FRICTION_LAWS = ["stribeck", "coulomb_viscous", "lugre"]  # a categorical axis, not in alphabetical order


def categorical_table(base):
    """The first three grid points of the noise study as a categorical sweep over friction laws, with
    no position error converged anywhere (a panel with nothing to draw)."""
    table = copy.deepcopy(base)
    table["study"] = "synthetic_categorical"
    table["scenario"]["sweep"] = {"plant.friction.law": {"values": FRICTION_LAWS, "label": "friction law"}}
    rows = [copy.deepcopy(r) for r in base["rows"] if r["grid_index"] < len(FRICTION_LAWS)]
    for r in rows:
        r["parameters"] = {"plant.friction.law": FRICTION_LAWS[r["grid_index"]]}
        s = r["position"]["rms_after_convergence"]
        s.update(median=None, q05=None, q95=None)
        s["values"] = [None] * len(s.get("values", []))
    table["rows"] = rows
    return table


def main():
    started = time.monotonic()
    check_the_checker()
    results = ROOT / "results"
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        for name in ("paper_example", "theorem2", "discretizations", "stick_slip", "identification", "tuned_gains"):
            shutil.copytree(results / name, work / name)
        plot_figures.plot_paper_example(work / "paper_example")
        plot_figures.plot_theorem2(work / "theorem2")
        plot_figures.plot_discretizations(work / "discretizations")
        plot_figures.plot_stick_slip(work / "stick_slip")
        plot_identification.plot_identification(work / "identification" / "id.json")
        (work / "estimates").mkdir()
        plot_estimates.plot_estimates(synthetic_estimates(work / "estimates"), work / "estimates" / "observers",
                                      0.0, 0.999)
        (work / "replay").mkdir()
        plot_closed_loop.plot_closed_loop(synthetic_replay(work / "replay"), work / "replay" / "closed_loop", 0.0, 0.999)
        plot_tuned_gains.main(["plot_tuned_gains.py", str(work / "tuned_gains" / "table.json"),
                               str(work / "tuned_gains")])
        tables = {p.parent.name: json.loads(p.read_text()) for p in sorted((results / "studies").glob("*/table.json"))}
        expect(tables, f"no published study tables under {results / 'studies'}")
        noise = tables["noise_sensitivity"]
        published_values = any("values" in t["rows"][0]["velocity"]["rms_after_convergence"] for t in tables.values())
        tables["synthetic_two_parameters"] = two_parameter_table(noise)
        if not published_values:  # results/ from before tables listed per-seed values
            tables["synthetic_two_parameters"] = with_per_seed_values(tables["synthetic_two_parameters"], 0.2)
        tables["synthetic_converged_at_once"] = with_per_seed_values(converged_at_once_table(noise), 0.0)
        tables["synthetic_categorical"] = with_per_seed_values(categorical_table(noise), 0.2)
        expect(plot_table.axis_values(tables["synthetic_categorical"], "plant.friction.law") == FRICTION_LAWS,
               "a categorical axis out of the scenario's order")
        traces = {name: results / "studies" / name / "traces" for name in tables}
        if not any(d.is_dir() for d in traces.values()):  # results/ from before studies kept traces
            traces["synthetic_two_parameters"] = synthetic_trace(tables["synthetic_two_parameters"], work / "traces")
        traces["synthetic_converged_at_once"] = synthetic_trace(noise, work / "exact_traces", exact=True)
        for name, table in tables.items():
            out = work / "studies" / name
            out.mkdir(parents=True)
            plot_table.render(table, out, traces.get(name))
            for trace in sorted(traces[name].glob("*.csv")) if traces.get(name, Path()).is_dir() else []:
                figure = out / f"{table['study']}_trace_{trace.stem}.png"
                expect(figure.exists() or name == "synthetic_converged_at_once",
                       f"{name}: a trace {trace.name} and no figure")
            if table["scenario"].get("sweep"):
                expect((out / f"{table['study']}_errors.png").exists(), f"{name}: a sweep and no error figure")
        _, pareto_caption = plot_pareto.plot(tables["paper_example"],
                                             json.loads((results / "bench" / "step_cost.json").read_text()),
                                             work / "studies" / "paper_example")
        # results/bench/step_cost.json times every estimator the paper example runs (the two
        # EKFs on the paper's model too), so none may be left out of its Pareto figure for want of one.
        expect("no step-cost benchmark" not in pareto_caption,
               f"paper_example: an estimator without its step-cost row in the Pareto figure: {pareto_caption}")
        once = (work / "studies" / "synthetic_converged_at_once" / "figures.md").read_text()
        expect("no seeds figure: every seed gives the same error" in once,
               f"seeds that do not differ: figures.md does not say why there is no seeds figure:\n{once}")
        for name, table in tables.items():
            figure = work / "studies" / name / f"{table['study']}_seeds.png"
            varies = table["seeds"]["count"] > 1 and name != "synthetic_converged_at_once" and \
                "values" in table["rows"][0]["velocity"]["rms_after_convergence"]
            expect(figure.exists() == varies, f"{name}: a seeds figure {'missing' if varies else 'drawn'}")
        paper = (work / "studies" / "paper_example" / "figures.md").read_text()
        expect("no seeds figure: one seed per grid point" in paper, f"one seed: figures.md does not say why:\n{paper}")
        expect("no trace figure of `g3_r0.csv`: g3_r0.csv: every estimate equals the truth" in once,
               f"a trace whose estimates are the truth: figures.md does not say why it has no figure:\n{once}")
        expect(not list((work / "studies" / "synthetic_converged_at_once").glob("*_trace_*.png")),
               "a trace whose estimates are the truth got a figure")
        two = "synthetic_two_parameters"
        expect((work / "studies" / two / f"{two}_convergence.png").exists(), f"{two}: no faceted convergence figure")
        for figure in ("errors", "convergence", "seeds"):
            expect((work / "studies" / "synthetic_categorical" / f"synthetic_categorical_{figure}.png").exists(),
                   f"a categorical sweep: no {figure} figure")
        once = (work / "studies" / "synthetic_converged_at_once" / "figures.md").read_text()
        expect("no convergence figure: every estimator converged at t = 0" in once,
               f"a study converged at once: figures.md does not say why there is no convergence figure:\n{once}")
        expect(not (work / "studies" / "synthetic_converged_at_once" /
                    "synthetic_converged_at_once_convergence.png").exists(),
               "a study converged at once got a convergence figure")
    for f in failures:
        print("FAIL:", f)
    print(f"checked {len(checked)} figures in {time.monotonic() - started:.1f} s: {', '.join(checked)}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
