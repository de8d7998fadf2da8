#!/usr/bin/python3
"""A markdown table of groups of cfgail runs: per group the final test success (mean +- std over
runs), the mean over epochs (area under the success curve), the env steps at which the mean curve
first reaches 0.5 and 0.9, wall time per run, and a Welch t-test p-value of each group's final
success against the first group's.

    summarise.py LABEL=RUN[,RUN...] ... [--out SUMMARY.md]
"""
import argparse
import math
import sys

from plot_curves import read_progress


def welch_p(a, b):
    """Two-sided Welch t-test p-value of the means of a and b (normal approximation of t)."""
    if len(a) < 2 or len(b) < 2:
        return float("nan")
    ma, mb = sum(a) / len(a), sum(b) / len(b)
    va = sum((x - ma) ** 2 for x in a) / (len(a) - 1)
    vb = sum((x - mb) ** 2 for x in b) / (len(b) - 1)
    se = math.sqrt(va / len(a) + vb / len(b))
    if se == 0:
        return 1.0 if ma == mb else 0.0
    return math.erfc(abs(ma - mb) / se / math.sqrt(2))


def mean_std(values):
    m = sum(values) / len(values)
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / len(values))


def first_reach(steps, curve, level):
    return next((f"{int(s):,}" for s, c in zip(steps, curve) if c >= level), "never")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("groups", nargs="+", help="LABEL=RUN[,RUN...]")
    parser.add_argument("--out", help="write the table here as well as to stdout")
    args = parser.parse_args()
    lines = ["| group | runs | epochs | final success | mean success (AUC) | steps to 0.5 | "
             "steps to 0.9 | wall time per run | p vs first |", "|---" * 9 + "|"]
    first_final = None
    for group in args.groups:
        label, _, runs = group.partition("=")
        if not runs:
            sys.exit(f"summarise: '{group}': expected LABEL=RUN[,RUN...]")
        tables = [read_progress(r) for r in runs.split(",")]
        epochs = min(len(t) for t in tables)
        if epochs == 0:
            sys.exit(f"summarise: {label}: a run has no finished epoch")
        success = [[row["test/success_rate"] for row in t[:epochs]] for t in tables]
        final = [s[-1] for s in success]
        steps = [row["env_steps"] for row in tables[0][:epochs]]
        curve = [sum(s[e] for s in success) / len(success) for e in range(epochs)]
        auc = mean_std([sum(s) / len(s) for s in success])
        wall = mean_std([t[epochs - 1]["wall_s"] / 60 for t in tables])
        fm, fs = mean_std(final)
        first_final = first_final if first_final is not None else final
        p = welch_p(final, first_final) if final is not first_final else float("nan")
        lines.append(f"| {label} | {len(tables)} | {epochs} | {fm:.2f} +- {fs:.2f} | "
                     f"{auc[0]:.2f} +- {auc[1]:.2f} | {first_reach(steps, curve, 0.5)} | "
                     f"{first_reach(steps, curve, 0.9)} | {wall[0]:.0f} min | "
                     f"{'-' if math.isnan(p) else f'{p:.3f}'} |")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
