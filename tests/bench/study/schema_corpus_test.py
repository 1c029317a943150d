#!/usr/bin/env python3
"""The published JSON Schemas against what stobench reads and writes.

Usage: schema_corpus_test.py REPOSITORY_ROOT STOBENCH

  - docs/scenario.schema.json is a valid JSON Schema (draft 2020-12, with Debian's python3-jsonschema);
  - every built-in scenario (bench/scenarios/) passes both the schema and `stobench validate`;
  - every file of the bad-scenario corpus (tests/data/bad_scenarios/) is rejected by `stobench validate`,
    and by the schema too, except the files of SCHEMA_GAPS: what JSON Schema cannot express. Exactly
    those pass the schema, so a new gap fails the test, and so does a listed file the schema starts to
    reject (remove it from the list then). A file that is not JSON is rejected by the schema as by any
    JSON reader;
  - docs/table.schema.json passes every results table of results/ (stobench/table/v2, as the study
    runner writes them), and rejects a copy of one with a required field removed or of a wrong type.
Exit code 0 when every check holds, 1 with one line per failure otherwise.
"""
import copy
import json
import subprocess
import sys
from pathlib import Path

import jsonschema

# The bad files the schema cannot reject, each with the reason JSON Schema cannot say it.
SCHEMA_GAPS = {
    "duplicate_labels.json": "labels must differ across estimators, and a label defaults to the name: uniqueItems "
    "compares whole items, not one key of them with a default",
    "bad_friction_value.json": "static_friction >= coulomb relates two values of the document; a schema bounds a "
    "value by constants only",
    "bad_sweep_value_in_grid.json": "a swept value is checked at the field its path names (sampling.delta > 0); the "
    "schema sees a list of numbers, not where the grid puts them",
    "sweep_unknown_path.json": "a sweep path must name a field present in the scenario; a schema cannot resolve a "
    "path given as data",
}

ROOT, STOBENCH = (Path(sys.argv[1]).resolve(), sys.argv[2]) if len(sys.argv) == 3 else sys.exit(__doc__)


def schema_validator(path):
    schema = json.loads(path.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def schema_errors_of(validator, document):
    """The schema's errors for a document, one line each ([] when it passes)."""
    return [f"$.{'.'.join(map(str, e.absolute_path))}: {e.message}" for e in validator.iter_errors(document)]


def schema_errors(validator, path):
    """The schema's errors for the file at path (a file that is not JSON has that one)."""
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        return [f"not JSON: {e}"]
    return schema_errors_of(validator, document)


def files_stobench_accepts(paths):
    """The files `stobench validate` reports valid, from one run over all of them."""
    run = subprocess.run([STOBENCH, "validate", *map(str, paths)], capture_output=True, text=True, timeout=60)
    valid = {line.split(": valid (")[0] for line in run.stdout.splitlines() if ": valid (" in line}
    expected_code = 0 if len(valid) == len(paths) else 2
    if run.returncode != expected_code:
        sys.exit(f"stobench validate exited with {run.returncode}, not {expected_code}:\n{run.stdout}{run.stderr}")
    return {Path(v) for v in valid}


def scenario_failures():
    validator = schema_validator(ROOT / "docs/scenario.schema.json")
    built_in = sorted((ROOT / "bench/scenarios").glob("*.json"))
    corpus = sorted((ROOT / "tests/data/bad_scenarios").glob("*.json"))
    if len(built_in) < 5 or len(corpus) < 20:
        return [f"too few files: {len(built_in)} built-in scenarios, {len(corpus)} bad ones"]
    accepted = files_stobench_accepts(built_in + corpus)
    failures = []
    for path in built_in:
        if path not in accepted:
            failures.append(f"{path}: stobench validate rejects a built-in scenario")
        failures += [f"{path}: the schema rejects a built-in scenario: {e}" for e in schema_errors(validator, path)]
    gaps = set()
    for path in corpus:
        if path in accepted:
            failures.append(f"{path}: stobench validate accepts a file of the bad-scenario corpus")
        elif not schema_errors(validator, path):
            gaps.add(path.name)
    for name in sorted(gaps - SCHEMA_GAPS.keys()):
        failures.append(f"{name}: the schema accepts it, stobench validate does not: tighten "
                        "docs/scenario.schema.json, or list it in SCHEMA_GAPS with why a schema cannot reject it")
    for name in sorted(SCHEMA_GAPS.keys() - gaps):
        failures.append(f"{name}: listed in SCHEMA_GAPS, but the schema rejects it (or it is gone): remove it there")
    return failures


TABLE_SCHEMA = "stobench/table/v2"


def table_failures():
    """docs/table.schema.json passes every published table, and rejects a table with a field removed or of a
    wrong type (so a schema that accepts anything cannot pass)."""
    validator = schema_validator(ROOT / "docs/table.schema.json")
    tables = []
    for path in sorted((ROOT / "results").rglob("*.json")):
        document = json.loads(path.read_text(encoding="utf-8"))
        if isinstance(document, dict) and document.get("schema") == TABLE_SCHEMA:
            tables.append((path, document))
    table_files = {path for path, _ in tables}
    failures = [f"{path}: named table.json, but not a {TABLE_SCHEMA} table"
                for path in sorted((ROOT / "results").rglob("table.json")) if path not in table_files]
    if len(tables) < 5:
        return failures + [f"only {len(tables)} published tables of {TABLE_SCHEMA} under results/"]
    for path, document in tables:
        failures += [f"{path}: {e}" for e in schema_errors_of(validator, document)]
    path, document = tables[0]
    mutations = {
        "rows[0].velocity removed": lambda t: t["rows"][0].pop("velocity"),
        "rows[0].runs a string": lambda t: t["rows"][0].__setitem__("runs", "5"),
        "rows[0].position.peak.count a fraction": lambda t: t["rows"][0]["position"]["peak"].__setitem__("count", 0.5),
        "scenario_fingerprint removed": lambda t: t.pop("scenario_fingerprint"),
    }
    for what, mutate in mutations.items():
        mutated = copy.deepcopy(document)
        mutate(mutated)
        if not schema_errors_of(validator, mutated):
            failures.append(f"{path} with {what}: the table schema accepts it")
    return failures


def main():
    failures = scenario_failures() + table_failures()
    for f in failures:
        print(f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
