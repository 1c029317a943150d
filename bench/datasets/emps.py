#!/usr/bin/env python3
"""The EMPS benchmark's files as stobench logs.

EMPS (Janot, Gautier and Brunot, "Data Set and Reference Models of EMPS", Workshop on Nonlinear
System Identification Benchmarks, 2019; nonlinearbenchmark.org) is a real prismatic drive: a DC
motor, a ball screw and a cart, in closed loop at 1 kHz. Its two MATLAB files become logs in the
format of docs/identification.md:

  DATA_EMPS.mat         -> DATA_EMPS.csv          (the estimation run)
  DATA_EMPS_PULSES.mat  -> DATA_EMPS_PULSES.csv   (the cross-validation run, with force pulses)

with the columns t [s], q [m] (qm, the encoder's raw, quantized position), u [N] (the motor force
gtau * vir), and, read by `stobench replay` only (other commands ignore them), qg [m] (the loop's reference
position) and, in the PULSES run, pulses [N] (the benchmark's pulses_N; the logged vir holds them as
volts, docs/identification.md). The gains gtau, kp, kv, the saturation of vir and the source file's
SHA-256 go in the log's leading comment, as JSON (`stobench replay` reads them).

The files are checked against the benchmark's published SHA-256 sums; a file that differs is
refused. Where they are: --data-dir, else $STOBENCH_EMPS_DIR, else ../shared/data/emps beside the
repository.

Usage: emps.py --out DIR [--data-dir DIR]
"""

import argparse
import hashlib
import json
import os
import sys
from pathlib import Path

SOURCES = {
    "DATA_EMPS.mat": "6cf6814ae14618795da0101aae2bb97ff0c6351b0501b5492751b02b07facf7e",
    "DATA_EMPS_PULSES.mat": "0eab75bb1f6b16228ee78791343a88bf9bfd9a51036ac9807d7b5fc11c0e1704",
}
CITATION = ("A. Janot, M. Gautier, M. Brunot, Data Set and Reference Models of EMPS, Workshop on Nonlinear "
            "System Identification Benchmarks, Eindhoven, 2019")
WHERE_TO_GET = ("download the EMPS benchmark (DATA_EMPS.mat, DATA_EMPS_PULSES.mat) from nonlinearbenchmark.org "
                "and pass its folder with --data-dir or STOBENCH_EMPS_DIR")
REPOSITORY = Path(__file__).resolve().parents[2]
# The drive's saturation |vir| <= 10 V: the benchmark's description states it, its files do not hold it.
VIR_LIMIT_V = 10.0


class EmpsError(Exception):
    """A missing, altered or malformed benchmark file; the message names it and the fix."""


def data_dir(given=None):
    """The folder of the benchmark's files: given, else $STOBENCH_EMPS_DIR, else ../shared/data/emps."""
    folder = Path(given or os.environ.get("STOBENCH_EMPS_DIR") or REPOSITORY.parent / "shared" / "data" / "emps")
    if not folder.is_dir():
        raise EmpsError(f"{folder}: no such folder; {WHERE_TO_GET}")
    return folder


def sha256(path):
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def verify(path):
    """The file's SHA-256, if it is the benchmark's own; EmpsError otherwise."""
    path = Path(path)
    if path.name not in SOURCES:
        raise EmpsError(f"{path}: not a file of the EMPS benchmark (expected one of {', '.join(SOURCES)})")
    if not path.is_file():
        raise EmpsError(f"{path}: missing; {WHERE_TO_GET}")
    actual = sha256(path)
    if actual != SOURCES[path.name]:
        raise EmpsError(f"{path}: SHA-256 {actual} differs from the benchmark's {SOURCES[path.name]}: the file is "
                        f"altered or incomplete; {WHERE_TO_GET}")
    return actual


def load(path):
    """The benchmark's variables of a verified file, as flat float arrays (gtau, kp, kv as floats)."""
    import numpy as np
    import scipy.io

    digest = verify(path)
    mat = scipy.io.loadmat(path)
    names = ["t", "qm", "qg", "vir", "gtau", "kp", "kv"] + (["pulses_N"] if "PULSES" in Path(path).name else [])
    missing = [n for n in names if n not in mat]
    if missing:
        raise EmpsError(f"{path}: no variable {', '.join(missing)}")
    data = {n: np.asarray(mat[n], dtype=float).ravel() for n in names}
    for n in ("gtau", "kp", "kv"):
        data[n] = float(data[n][0])
    data["sha256"] = digest
    return data


def log_csv(data, source):
    """The log's text: a JSON comment (source, checksum, gains, citation), the header, the rows."""
    u = data["gtau"] * data["vir"]  # the motor force [N]
    header = {"kind": "emps_log", "source": Path(source).name, "sha256": data["sha256"], "citation": CITATION,
              "u": "gtau * vir", "gtau_N_per_V": data["gtau"], "kp_per_s": data["kp"], "kv_V_s_per_m": data["kv"],
              "vir_limit_V": VIR_LIMIT_V}
    columns = [("t [s]", data["t"]), ("q [m]", data["qm"]), ("u [N]", u), ("qg [m]", data["qg"])]
    if "pulses_N" in data:
        columns.append(("pulses [N]", data["pulses_N"]))
    lines = ["# " + line for line in json.dumps(header, indent=2).splitlines()]
    lines.append(", ".join(name for name, _ in columns))
    # repr: the shortest text that reads back to the same double.
    lines += [", ".join(repr(float(c[k])) for _, c in columns) for k in range(len(data["t"]))]
    return "\n".join(lines) + "\n"


def convert(folder, out):
    """Writes out/<name>.csv for each benchmark file of folder; returns their paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name in SOURCES:
        source = Path(folder) / name
        target = out / (Path(name).stem + ".csv")
        tmp = target.with_name(target.name + ".tmp")
        tmp.write_text(log_csv(load(source), source))
        os.replace(tmp, target)  # whole or not at all
        written.append(target)
    return written


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="the folder for the logs")
    parser.add_argument("--data-dir", help="the folder of DATA_EMPS.mat and DATA_EMPS_PULSES.mat")
    args = parser.parse_args(argv)
    try:
        for path in convert(data_dir(args.data_dir), args.out):
            print(f"wrote {path}")
    except EmpsError as e:
        print(f"emps.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
