#!/usr/bin/env python3
"""Compares a consumer's estimates with the bench's: the same t, q_hat and qdot_hat in every row.

The two ran the same observer with the same model in the same order of operations, so they must
agree exactly (no tolerance). Usage: compare_estimates.py REFERENCE.csv CONSUMER.csv (exit 1 on a
difference, naming the first row and column).
"""

import csv
import sys

COLUMNS = ("t", "q_hat", "qdot_hat")


def rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def main():
    reference, consumer = rows(sys.argv[1]), rows(sys.argv[2])
    if len(reference) != len(consumer) or not reference:
        print(f"{len(reference)} reference rows, {len(consumer)} consumer rows")
        return 1
    for i, (r, c) in enumerate(zip(reference, consumer)):
        for column in COLUMNS:
            if float(r[column]) != float(c[column]):
                print(f"row {i + 1}, {column}: bench {r[column]}, consumer {c[column]}")
                return 1
    print(f"  {len(reference)} rows equal to the bench's")
    return 0


if __name__ == "__main__":
    sys.exit(main())
