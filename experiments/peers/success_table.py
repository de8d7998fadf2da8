#!/usr/bin/env python3
"""Test success at the same env steps, trainer beside trainer: a Markdown table with one row per
env-step count that every run of every column reached, each cell the mean over a column's runs
(seeds) with its sample std and n, and a last row per --bar with the first env steps at which
that mean reaches it (over every shared count, also those --every leaves out of the table).

A column is NAME=GLOB: the GLOB matches SB3 CSVs of sb3_her.py (env_steps, test_success) or
cfgail run directories (their progress.csv: env_steps, test/success_rate). Standard library only.

usage:
  experiments/peers/success_table.py \\
      "SB3 on GR FetchReach-v4=runs/peers/sb3-gr-FetchReach-s*.csv" \\
      "cfgail her=runs/peers/her-FetchReach-s*"
"""
import argparse
import csv
import glob
import os
import statistics
import sys


def curve(path):
    """{env_steps: test success} of one run: an SB3 CSV or a cfgail run directory."""
    if os.path.isdir(path):
        rows = list(csv.DictReader(open(os.path.join(path, "progress.csv"))))
        return {int(float(r["env_steps"])): float(r["test/success_rate"]) for r in rows}
    rows = list(csv.DictReader(open(path)))
    return {int(r["env_steps"]): float(r["test_success"]) for r in rows}


def column(spec):
    """(name, [curve per run]) of a NAME=GLOB argument; exits when the glob matches nothing."""
    name, sep, pattern = spec.partition("=")
    if not sep:
        sys.exit(f"success_table: {spec!r}: expected NAME=GLOB")
    paths = sorted(glob.glob(pattern))
    if not paths:
        sys.exit(f"success_table: {pattern!r} matches no run")
    return name, [curve(p) for p in paths]


def cell(values):
    """mean (sample std, n) of values; the std is left out for one value."""
    mean = statistics.mean(values)
    spread = f" ± {statistics.stdev(values):.2f}" if len(values) > 1 else ""
    return f"{mean:.2f}{spread} (n {len(values)})"


def first_reaching(runs, steps, bar):
    """The first of `steps` at which the mean success of `runs` reaches `bar`, else "not reached"."""
    for s in steps:
        if statistics.mean(r[s] for r in runs) >= bar:
            return f"{s:,}"
    return "not reached"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("columns", nargs="+", help="NAME=GLOB, one per trainer")
    parser.add_argument("--bar", type=float, action="append",
                        help="a success whose first env steps the last rows give (repeatable; "
                             "default 0.9)")
    parser.add_argument("--every", type=int, default=0,
                        help="print only the rows at multiples of these env steps (default: all)")
    args = parser.parse_args()
    columns = [column(c) for c in args.columns]
    steps = sorted(set.intersection(*(set(r) for _, runs in columns for r in runs)))
    if not steps:
        sys.exit("success_table: the runs share no env-step count")
    print("| env steps | " + " | ".join(name for name, _ in columns) + " |")
    print("|---" * (len(columns) + 1) + "|")
    shown = [s for s in steps if args.every <= 0 or s % args.every == 0]
    for s in shown:
        print(f"| {s:,} | " + " | ".join(cell([r[s] for r in runs]) for _, runs in columns) + " |")
    for bar in args.bar or [0.9]:
        print(f"| first mean >= {bar:g} | " +
              " | ".join(first_reaching(runs, steps, bar) for _, runs in columns) + " |")


if __name__ == "__main__":
    main()
