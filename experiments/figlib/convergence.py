"""The 10-demo runs trained on towards convergence (more epochs than their method's usual runs):
whether each method's learning curve has gone flat, and whether their first epochs repeat the
usual runs of the same seeds (same demos, goals and seed: the same computation gives the same
rows)."""
import numpy as np

from figlib.claims import by_seed
from figlib.runs import group_of, longer_groups
from figlib.stats import ALPHA, mean_std_text, paired
from plot_curves import read_progress

# a curve is flat when it has not risen over this many last epochs
FLAT_EPOCHS = 30
# progress.csv columns that time the run rather than say what it computed
TIMING = ("wall_s", "time/updates_per_s")


def rise(run, epochs):
    """How much the run's test success rose over its last `epochs` epochs: the least-squares
    slope over them times (epochs - 1)."""
    success = [row["test/success_rate"] for row in read_progress(run)[-epochs:]]
    return float(np.polyfit(np.arange(len(success)), success, 1)[0] * (len(success) - 1))


def start_difference(run, usual):
    """The largest |difference| between the run's first epochs and the usual run's epochs, over
    every column both have except the timing ones (0: the same rows); None when the usual run
    has more epochs than the run."""
    mine, theirs = read_progress(run), read_progress(usual)
    if len(theirs) > len(mine):
        return None
    return max((abs(a[k] - b[k]) for a, b in zip(mine, theirs)
                for k in a.keys() & b.keys() if k not in TIMING), default=0.0)


def start_text(runs, usual_runs):
    """'k of n identical' for the runs whose seed has a usual run, with the largest difference
    of the others; '-' when no seed has one."""
    usual = by_seed({r: r for r in usual_runs})
    differences = [start_difference(r, usual[s]) for s, r in sorted(by_seed({r: r for r in runs})
                                                                    .items()) if s in usual]
    differences = [d for d in differences if d is not None]
    if not differences:
        return "-"
    same = sum(d == 0 for d in differences)
    text = f"{same} of {len(differences)} identical"
    return text if same == len(differences) else \
        text + f" (largest difference {max(differences):.3g})"


def flat_verdict(test):
    """Whether the runs' rises show the curve still rising, falling or flat (the interval
    across 0)."""
    if test is None:
        return "too few runs"
    if test.low > 0:
        return "still rising"
    if test.high < 0:
        return "falling"
    return "flat: no rise shown"


def convergence_lines(task, by_demos):
    """Markdown lines: per group of runs trained on towards convergence, the rise of its curve
    over the last FLAT_EPOCHS epochs, its confidence interval over the runs and a verdict, and
    how many runs repeat the usual runs' epochs; empty without such runs."""
    labels = by_demos.get(10, {})
    rows = []
    for label, runs in longer_groups(by_demos, 10):
        epochs = min(len(read_progress(r)) for r in runs)
        window = min(FLAT_EPOCHS, epochs)
        rises = [rise(r, window) for r in runs]
        test = paired(rises, [0.0] * len(rises))
        interval = "-" if test is None else f"[{test.low:+.3f}, {test.high:+.3f}]"
        usual = group_of(labels, label.method, {})
        rows.append(f"| {label} | {len(runs)} | {epochs} | {window} | "
                    f"{mean_std_text(rises, 3)} | {interval} | {flat_verdict(test)} | "
                    f"{start_text(runs, usual) if usual else '-'} |")
    if not rows:
        return []
    return [f"### {task}, 10 demos: towards convergence", "",
            f"Per group of runs trained for more epochs than their method's usual runs: the "
            f"epochs all its runs have, the rise of each run's test success over the last of them "
            f"(least-squares slope times the epochs spanned; at most {FLAT_EPOCHS}) as mean +- "
            f"sample std, its {1 - ALPHA:.0%} confidence interval (Student's t over the runs), "
            f"whether the curve is still rising, and how many runs' first epochs repeat the "
            f"usual run of their seed in every column of progress.csv but the timing ones.", "",
            "| group | runs | epochs | last epochs | rise over them | "
            f"{1 - ALPHA:.0%} CI | verdict | first epochs as the usual runs |",
            "|---|---|---|---|---|---|---|---|"] + rows + [""]
