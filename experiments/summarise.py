#!/usr/bin/python3
"""A markdown table of groups of cfgail runs: per group the final test success (mean +- sample
std over runs), the mean over epochs (area under the success curve), the env steps at which the mean curve
first reaches 0.5 and 0.9, wall time per run and in all, and a Welch t-test p-value of each
group's final success against the first group's; where every run has an eval.json of its last
epoch (`cfgail eval`), also the evaluated success and its p-value.

    summarise.py LABEL=RUN[,RUN...] ... [--out SUMMARY.md]
"""
import argparse
import json
import math
import os
import sys

from figlib.stats import mean_std_text, welch_p
from plot_curves import parse_groups, read_progress


def first_reach(steps, curve, level):
    return next((f"{int(s):,}" for s, c in zip(steps, curve) if c >= level), "never")


def eval_success(run_dir, epoch):
    """(success rate, episodes) of <run_dir>/eval.json when it evaluated `epoch`, else None."""
    try:
        with open(os.path.join(run_dir, "eval.json")) as f:
            result = json.load(f)
    except OSError:
        return None
    return (result["success_rate"], result["episodes"]) if result.get("epoch") == epoch else None


def p_text(values, first):
    """Welch p of values vs first as table text; '-' for the first group itself or no data."""
    if values is None or first is None or values is first:
        return "-"
    p = welch_p(values, first)
    return "-" if math.isnan(p) else f"{p:.3f}"


def summary_lines(groups):
    """The markdown table (a list of lines) of [(label, [run, ...])] groups; p-values are against
    the first group's final (and evaluated) success."""
    lines = ["| group | runs | epochs | final success | mean success (AUC) | steps to 0.5 | "
             "steps to 0.9 | wall time per run | wall time in all | p vs first | "
             "evaluated success | p vs first |",
             "|---" * 12 + "|"]
    first_final = first_eval = None
    for label, runs in groups:
        tables = [read_progress(r) for r in runs]
        epochs = min(len(t) for t in tables)
        if epochs == 0:
            sys.exit(f"summarise: {label}: a run has no finished epoch")
        success = [[row["test/success_rate"] for row in t[:epochs]] for t in tables]
        final = [s[-1] for s in success]
        steps = [row["env_steps"] for row in tables[0][:epochs]]
        curve = [sum(s[e] for s in success) / len(success) for e in range(epochs)]
        auc = [sum(s) / len(s) for s in success]
        wall = sum(t[epochs - 1]["wall_s"] / 60 for t in tables) / len(tables)
        # the compute the group took: every run to its own last epoch
        hours = sum(t[-1]["wall_s"] for t in tables) / 3600
        first_final = first_final if first_final is not None else final
        # the last checkpoint's evaluation (more episodes than one epoch's test), when all have it
        evals = [eval_success(r, len(t)) for r, t in zip(runs, tables)]
        evaluated, eval_text = None, "-"
        if all(e is not None for e in evals) and all(len(t) == epochs for t in tables):
            evaluated = [e[0] for e in evals]
            eval_text = f"{mean_std_text(evaluated)} ({min(e[1] for e in evals)} ep.)"
        if first_eval is None and label == groups[0][0]:
            first_eval = evaluated
        lines.append(f"| {label} | {len(tables)} | {epochs} | {mean_std_text(final)} | "
                     f"{mean_std_text(auc)} | {first_reach(steps, curve, 0.5)} | "
                     f"{first_reach(steps, curve, 0.9)} | {wall:.0f} min | {hours:.1f} h | "
                     f"{p_text(final, first_final)} | {eval_text} | "
                     f"{p_text(evaluated, first_eval)} |")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("groups", nargs="+", help="LABEL=RUN[,RUN...]")
    parser.add_argument("--out", help="write the table here as well as to stdout")
    args = parser.parse_args()
    text = "\n".join(summary_lines(parse_groups(args.groups, "summarise"))) + "\n"
    sys.stdout.write(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
