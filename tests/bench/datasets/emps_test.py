#!/usr/bin/env python3
"""bench/datasets/emps.py on the EMPS benchmark's own files: the checksums, an altered file refused,
the logs it writes, read back here and by stobench's own log reader, the reference fit, and the
observers on the encoder (stobench estimate) giving the published table, and the closed loop replayed
(stobench replay) within the paper's relative errors.

Usage: emps_test.py STOBENCH_BINARY   (the data from $STOBENCH_EMPS_DIR or ../shared/data/emps;
exit 77, which ctest reports as skipped, with a line saying so when they are not there)
"""

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "bench" / "datasets"))
import emps  # noqa: E402
import emps_window  # noqa: E402

SAMPLES = 24841  # 24.84 s at 1 kHz (the benchmark's description)
# Janot, Gautier and Brunot (2019): the IDIM-LS estimates of M, Fv, Fc and the offset on DATA_EMPS.
PUBLISHED_ESTIMATES = (95.1089, 203.5034, 20.3935, -3.1648)


def read_log(path):
    """(the leading JSON comment, the header's names, the rows as floats) of a log."""
    lines = Path(path).read_text().splitlines()
    comment = [line[2:] for line in lines if line.startswith("# ")]
    data = [line for line in lines if not line.startswith("#")]
    names = [n.strip() for n in data[0].split(",")]
    rows = [[float(c) for c in line.split(",")] for line in data[1:]]
    return json.loads("\n".join(comment)), names, rows


class Emps(unittest.TestCase):
    folder = None
    binary = None

    def test_the_files_are_the_benchmarks_own(self):
        for name, digest in emps.SOURCES.items():
            self.assertEqual(emps.verify(self.folder / name), digest)

    def test_an_altered_or_missing_file_is_refused_by_name(self):
        with tempfile.TemporaryDirectory() as tmp:
            altered = Path(tmp) / "DATA_EMPS.mat"
            shutil.copyfile(self.folder / "DATA_EMPS.mat", altered)
            with open(altered, "r+b") as f:
                f.seek(1000)
                byte = f.read(1)
                f.seek(1000)
                f.write(bytes([byte[0] ^ 1]))  # one bit
            with self.assertRaisesRegex(emps.EmpsError, f"{altered}: SHA-256 .* differs from the benchmark's"):
                emps.convert(tmp, Path(tmp) / "out")
            self.assertFalse((Path(tmp) / "out" / "DATA_EMPS.csv").exists())
            with self.assertRaisesRegex(emps.EmpsError, "DATA_EMPS_PULSES.mat: missing; download the EMPS"):
                emps.verify(Path(tmp) / "DATA_EMPS_PULSES.mat")
            with self.assertRaisesRegex(emps.EmpsError, "no such folder; download .* nonlinearbenchmark.org"):
                emps.data_dir(str(Path(tmp) / "nowhere"))

    def test_the_logs_hold_the_benchmarks_signals_exactly(self):
        import numpy as np
        import scipy.io

        with tempfile.TemporaryDirectory() as tmp:
            emps.convert(self.folder, tmp)
            for name in emps.SOURCES:
                mat = scipy.io.loadmat(self.folder / name)
                header, names, rows = read_log(Path(tmp) / (Path(name).stem + ".csv"))
                pulses = "PULSES" in name
                self.assertEqual(names, ["t [s]", "q [m]", "u [N]", "qg [m]"] + (["pulses [N]"] if pulses else []))
                self.assertEqual(len(rows), SAMPLES)
                self.assertEqual(header["sha256"], emps.SOURCES[name])
                self.assertEqual(header["gtau_N_per_V"], float(mat["gtau"][0, 0]))
                columns = np.array(rows).T
                # Exact: the text is repr(), which reads back to the same double.
                np.testing.assert_array_equal(columns[0], mat["t"].ravel())
                np.testing.assert_array_equal(columns[1], mat["qm"].ravel())
                np.testing.assert_array_equal(columns[2], mat["gtau"][0, 0] * mat["vir"].ravel())
                np.testing.assert_array_equal(columns[3], mat["qg"].ravel())
                if pulses:
                    np.testing.assert_array_equal(columns[4], mat["pulses_N"].ravel().astype(float))

    def test_the_reference_pipeline_reproduces_the_published_estimates(self):
        # Janot, Gautier and Brunot (2019): IDIM-LS on DATA_EMPS, value and standard deviation.
        published = {"inertia": (95.1089, 0.1085), "viscous": (203.5034, 1.1460), "coulomb": (20.3935, 0.1012),
                     "offset": (-3.1648, 0.0444)}
        with tempfile.TemporaryDirectory() as tmp:
            emps.convert(self.folder, tmp)
            out = Path(tmp) / "idim.json"
            run = subprocess.run([self.binary, "idim", str(Path(tmp) / "DATA_EMPS.csv"), "--offset", "--validate",
                                  str(Path(tmp) / "DATA_EMPS_PULSES.csv"), "--out", str(out)],
                                 capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            joint = json.loads(out.read_text())["joints"][0]
            for name, (value, sigma) in published.items():
                ours = joint["parameters"][name]
                self.assertLess(abs(ours["value"] - value), 2.0 * sigma, f"{name}: {ours} against {value} +- {sigma}")
                # Our standard errors are the same least squares' : within 10 % of the published ones.
                self.assertAlmostEqual(ours["standard_error"], sigma, delta=0.1 * sigma, msg=name)
            # The published relative force error is 4.08 %; the filters' edges and the decimation's
            # phase (MATLAB keeps the last sample, we the first) move it by a few hundredths.
            self.assertAlmostEqual(joint["relative_error"], 0.0408, delta=0.001)
            # The cross-test run has 5 N pulses the model does not know: a larger error, still a fit.
            validation = joint["validation"][0]["relative_error"]
            self.assertGreater(validation, joint["relative_error"])
            self.assertLess(validation, 0.10)

    def test_the_observers_on_the_encoder_give_the_published_table(self):
        # The demo's commands: the project's own fit of DATA_EMPS, then every estimator on the encoder
        # against the zero-phase reference, the rules at the encoder's sigma (5e-8 m / sqrt(12)).
        root = Path(__file__).resolve().parents[3]
        published = json.loads((root / "results" / "emps" / "observers_DATA_EMPS.json").read_text())
        with tempfile.TemporaryDirectory() as tmp:
            emps.convert(self.folder, tmp)
            # As scripts/demo.sh, without the law comparison (a Stribeck fit the log cannot identify), with
            # independent shooting segments (a closed-loop log).
            fit = subprocess.run([self.binary, "identify", "DATA_EMPS.csv", "--model", "coulomb_viscous", "--offset",
                                  "--no-law-comparison", "--independent-segments", "--out", "id.json"],
                                 capture_output=True, text=True, cwd=tmp)
            self.assertEqual(fit.returncode, 0, fit.stderr)
            # The output-error fit agrees with the benchmark's equation-error reference (Janot, Gautier and
            # Brunot 2019: M 95.1089, Fv 203.5034, Fc 20.3935, offset -3.1648): each parameter within 3 of
            # its robust standard errors, which hold when the law is not the machine's (the linked segments'
            # free simulation drifts on this closed-loop log and put M at 163 kg, 1.7 robust errors off).
            joint = json.loads((Path(tmp) / "id.json").read_text())["results"]["joints"][0]
            for name, value in {"inertia": 95.1089, "viscous": 203.5034, "coulomb": 20.3935,
                                "offset": -3.1648}.items():
                ours = joint["parameters"][name]
                self.assertLess(abs(ours["value"] - value), 3.0 * ours["robust_standard_error"], f"{name}: {ours}")
            self.assertLess(abs(joint["parameters"]["inertia"]["value"] - 95.1089), 0.01 * 95.1089)
            run = subprocess.run([self.binary, "estimate", "DATA_EMPS.csv", "--identification", "id.json",
                                  "--reference", "zero_phase", "--noise-std", "1.443e-8", "--out", "est"],
                                 capture_output=True, text=True, cwd=tmp)
            self.assertEqual(run.returncode, 0, run.stderr)
            ours = json.loads((Path(tmp) / "est" / "summary.json").read_text())
            # The published window (scripts/demo.sh: 2.9 to 3.5 s, as the figure) from this run's traces.
            emps_window.write_window(Path(tmp) / "est" / "summary.json", Path(tmp) / "window.csv", 2.9, 3.5)
            with open(Path(tmp) / "window.csv", newline="") as f:
                our_window = list(csv.reader(f))
        self.assertEqual(ours["reference"], published["reference"])
        self.assertEqual([e["label"] for e in ours["estimators"]], [e["label"] for e in published["estimators"]])
        for mine, theirs in zip(ours["estimators"], published["estimators"]):
            self.assertEqual(mine["params"], theirs["params"], mine["label"])
            for key in ("rms", "max", "lag", "chattering"):
                # The same binary on the same samples gives the same bits; 1e-9 admits another libm.
                self.assertAlmostEqual(mine["reference_metrics"][key], theirs["reference_metrics"][key],
                                       delta=1e-9 * max(1.0, abs(theirs["reference_metrics"][key])),
                                       msg=f"{mine['label']}.{key}")
        # The traces hold the benchmark's data: only the window of the observers' own outputs is published,
        # with no measured column and no position estimate (which follows the encoder to its resolution).
        self.assertEqual(sorted(p.name for p in (root / "results" / "emps").glob("*.csv")),
                         ["observers_DATA_EMPS_window.csv"])
        with open(root / "results" / "emps" / "observers_DATA_EMPS_window.csv", newline="") as f:
            published_window = list(csv.reader(f))
        header = published_window[0]
        self.assertEqual(header[:2], ["t", "qdot_reference"])
        self.assertFalse([c for c in header if c == "q" or c.endswith("q_hat") and not c.endswith("qdot_hat")], header)
        self.assertEqual(header, our_window[0])
        self.assertEqual(len(published_window), len(our_window))
        times = [float(r[0]) for r in published_window[1:]]
        self.assertGreaterEqual(min(times), 2.9)
        self.assertLessEqual(max(times), 3.5)
        self.assertEqual(len(times), 601)  # 1 kHz over 0.6 s, both ends included
        for mine, theirs in zip(our_window[1:], published_window[1:]):
            for a, b in zip(mine, theirs):
                # As the table above: the same bits from the same binary, 1e-9 for another libm.
                self.assertAlmostEqual(float(a), float(b), delta=1e-9 * max(1.0, abs(float(b))))

    def test_the_closed_loop_replay_reproduces_the_measured_motion(self):
        # The benchmark's drive around the identified joint, driven by the recorded qg (stobench replay), with
        # the published reference estimates and with the project's fit (results/emps/id.json).
        root = Path(__file__).resolve().parents[3]
        published = ",".join(str(v) for v in PUBLISHED_ESTIMATES)
        # Janot, Gautier and Brunot (2019) simulate the loop with their estimates to 0.014 % in position and
        # 0.23 % in velocity on DATA_EMPS: a replay must do at least as well. The cross-test run has no
        # published figure; its bound is those times 1.5, the ratio of the reference pipeline's force errors
        # on the two runs (5.95 % / 4.03 %, results/emps/idim.json): a model is that much worse on it.
        bounds = {"DATA_EMPS": (0.014e-2, 0.23e-2), "DATA_EMPS_PULSES": (1.5 * 0.014e-2, 1.5 * 0.23e-2)}
        with tempfile.TemporaryDirectory() as tmp:
            emps.convert(self.folder, tmp)
            for name, (position_bound, velocity_bound) in bounds.items():
                run = subprocess.run([self.binary, "replay", f"{name}.csv", "--parameters", f"published={published}",
                                      "--identification", f"{root / 'results' / 'emps' / 'id.json'}=id",
                                      "--out", name], capture_output=True, text=True, cwd=tmp)
                self.assertEqual(run.returncode, 0, run.stderr)
                ours = json.loads((Path(tmp) / name / "summary.json").read_text())
                # The drive's equations from the logged positions give the logged force: within 0.5 % on
                # DATA_EMPS (0.24 % measured: the drive's own position differs from the log's by about an
                # encoder step; without the two-tap filter 3.3 %, kv 1 % off 1.0 %). In the cross-test run
                # the logged vir exceeds the drive's output by 5.07 V while a pulse of "5" is on: 3 % with
                # 5 V added (without the pulses, more than 200 %).
                self.assertLess(ours["drive_against_log"]["relative_error"], 0.005 if name == "DATA_EMPS" else 0.05)
                for r in ours["runs"]:
                    self.assertLess(r["position_relative_error"], position_bound, f"{name} {r['label']}")
                    self.assertLess(r["velocity_relative_error"], velocity_bound, f"{name} {r['label']}")
                # The published file is this run's.
                theirs = json.loads((root / "results" / "emps" / f"closed_loop_{name}.json").read_text())
                self.assertEqual([r["parameters"] for r in ours["runs"]], [r["parameters"] for r in theirs["runs"]])
                for mine, pub in zip(ours["runs"], theirs["runs"]):
                    for key in ("position_relative_error", "velocity_relative_error", "force_relative_error"):
                        self.assertAlmostEqual(mine[key], pub[key], delta=1e-9 * pub[key], msg=f"{name} {key}")

    def test_stobench_reads_the_log(self):
        with tempfile.TemporaryDirectory() as tmp:
            emps.convert(self.folder, tmp)
            out = Path(tmp) / "id.json"
            run = subprocess.run([self.binary, "identify", str(Path(tmp) / "DATA_EMPS.csv"), "--offset",
                                  "--inertia", "95", "--no-simulation-error", "--no-law-comparison", "--out", str(out)],
                                 capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            log = json.loads(out.read_text())["log"]
            self.assertEqual(log["samples"], SAMPLES)
            self.assertAlmostEqual(log["step"], 1e-3, delta=1e-7)  # the 1 kHz clock, to its jitter (< 5e-8 s)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    Emps.binary = str(Path(sys.argv.pop(1)).resolve())
    try:
        Emps.folder = emps.data_dir()
    except emps.EmpsError as e:
        print(f"emps_test.py: skipped: {e}")
        sys.exit(77)
    unittest.main(verbosity=2)
