#!/usr/bin/python3
"""Learning curves from cfgail run directories: test success rate against env steps, the mean
over the runs of each group as a line and their sample standard deviation as a band.

    plot_curves.py --out curve.png [--title T] [--column test/success_rate]
                   [--ylabel "test success rate"] LABEL=RUN[,RUN...] ...

Each LABEL=RUN,RUN names one group (e.g. goalgail=runs/a,runs/b). Also writes the plotted means
and stds to <out>.csv. Running it twice gives the same files.
"""
import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figlib.stats import nan_mean_std  # noqa: E402


def read_progress(run_dir):
    """The rows of <run_dir>/progress.csv as a list of dicts (empty cells dropped)."""
    path = f"{run_dir}/progress.csv"
    try:
        with open(path, newline="") as f:
            return [{k: float(v) for k, v in row.items() if v != ""} for row in csv.DictReader(f)]
    except OSError as e:
        sys.exit(f"plot_curves: {path}: {e.strerror}")


def group_curve(runs, column):
    """env steps [E] and the mean and sample std [E] (NaN for one run) of `column` over runs, cut
    to the shortest run."""
    tables = [read_progress(r) for r in runs]
    epochs = min(len(t) for t in tables)
    if epochs == 0:
        sys.exit(f"plot_curves: no finished epoch in {', '.join(runs)}")
    values = np.array([[row[column] for row in t[:epochs]] for t in tables])
    steps = np.array([row["env_steps"] for row in tables[0][:epochs]])
    return steps, *nan_mean_std(values)


def parse_groups(specs, tool):
    """LABEL=RUN[,RUN...] strings -> [(label, [run, ...])], exiting with a message on a bad one."""
    groups = []
    for spec in specs:
        label, _, runs = spec.partition("=")
        if not runs:
            sys.exit(f"{tool}: '{spec}': expected LABEL=RUN[,RUN...]")
        groups.append((label, runs.split(",")))
    return groups


def plot_groups(ax, groups, column, ylabel):
    """Draws each (label, runs) group's mean line and std band of `column` on ax, the y axis
    named ylabel; returns the plotted rows (label, env_steps, mean, std)."""
    rows = []
    # a rate's band stays inside [0, 1]
    low, high = (0.0, 1.0) if column.endswith("success_rate") else (-np.inf, np.inf)
    for label, runs in groups:
        steps, mean, std = group_curve(runs, column)
        ax.plot(steps, mean, label=f"{label} (n={len(runs)})")
        ax.fill_between(steps, np.clip(mean - std, low, high), np.clip(mean + std, low, high),
                        alpha=0.25)
        rows += [(label, int(s), round(m, 6), round(d, 6)) for s, m, d in zip(steps, mean, std)]
    ax.set_xlabel("environment steps")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    # below the axes, so no curve is hidden behind it
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2, fontsize=8)
    return rows


def error_bars(stds):
    """stds as errorbar's yerr: None when none is finite (groups of one run have no std, and
    matplotlib's errorbar fails on errors that are all NaN)."""
    stds = np.asarray(stds, dtype=float)
    return stds if np.isfinite(stds).any() else None


def save_figure(fig, out, header, rows):
    """Writes fig to the PNG `out` (no timestamp, so reruns give the same bytes) and rows to
    <out without .png>.csv under header."""
    fig.tight_layout()
    fig.savefig(out, dpi=120, bbox_inches="tight", metadata={"Software": None})
    plt.close(fig)
    with open(out.rsplit(".", 1)[0] + ".csv", "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="PNG file to write")
    parser.add_argument("--title", default="", help="figure title")
    parser.add_argument("--column", default="test/success_rate", help="progress.csv column")
    parser.add_argument("--ylabel", default="test success rate", help="the y axis' name")
    parser.add_argument("groups", nargs="+", help="LABEL=RUN[,RUN...]")
    args = parser.parse_args()
    fig, ax = plt.subplots(figsize=(6, 4))
    rows = plot_groups(ax, parse_groups(args.groups, "plot_curves"), args.column, args.ylabel)
    ax.set_title(args.title)
    save_figure(fig, args.out, ["group", "env_steps", "mean", "std"], rows)


if __name__ == "__main__":
    main()
