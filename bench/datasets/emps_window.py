#!/usr/bin/env python3
"""The observers' estimates on an EMPS run over one time window, as one CSV to publish.

`stobench estimate` writes one trace per estimator with the measured position q beside the
estimates; those traces hold the benchmark's data, which is not ours to publish (the benchmark
states no licence; users download it). This keeps only what the observers and the reference
pipeline computed: t, the zero-phase reference velocity, and each estimator's velocity estimate
and, where it has one, its friction estimate (LABEL:qdot_hat, LABEL:xi_hat). No measured column
and no position estimate (which follows the encoder to its resolution) is written.

Usage: emps_window.py SUMMARY.json OUT.csv T0 T1   (SUMMARY.json: `stobench estimate`'s summary)
"""

import csv
import json
import sys
from pathlib import Path

# Columns computed from the measurement alone (the reference) or by an observer; q and q_hat are not.
SHARED = ("t", "qdot_reference")
PER_ESTIMATOR = ("qdot_hat", "xi_hat")


def window_rows(trace_path, t0, t1):
    with open(trace_path, newline="") as f:
        return [r for r in csv.DictReader(f) if t0 <= float(r["t"]) <= t1]


def write_window(summary_path, out_path, t0, t1):
    summary_path = Path(summary_path)
    summary = json.loads(summary_path.read_text())
    names, columns = [], []
    for e in summary["estimators"]:
        rows = window_rows(summary_path.with_name(e["trace"]), t0, t1)
        if not rows:
            sys.exit(f"emps_window: {e['trace']} has no sample in [{t0}, {t1}] s")
        if not names:
            names += list(SHARED)
            columns += [[r[name] for r in rows] for name in SHARED]
        elif [r["t"] for r in rows] != columns[0]:
            sys.exit(f"emps_window: {e['trace']} is not sampled at the times of the first trace")
        for name in PER_ESTIMATOR:
            if name in rows[0]:
                names.append(f"{e['label']}:{name}")
                columns.append([r[name] for r in rows])
    with open(out_path, "w", newline="") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(names)
        writer.writerows(zip(*columns))


if __name__ == "__main__":
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    write_window(sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]))
