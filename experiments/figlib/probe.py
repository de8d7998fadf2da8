"""The goal probe: D along the demonstrations with their own goal and with other goals in its
place (the runs' eval_goal_probe from `cfgail eval --rewards`), as figures and tables."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figlib.runs import IMITATION, evaluation_csv, ordered  # noqa: E402
from figlib.stats import bin_names, bins, mean_std, mean_std_cell, nan_mean_std  # noqa: E402
from plot_curves import error_bars, save_figure  # noqa: E402


# goal shifts |g' - g| that split the goal-sensitivity probe's rows
SHIFT_BINS = [0.05, 0.1, 0.2, 0.3]


# the goal probe's columns: D along the whole demo, and over its last steps (the object at g),
# with their names in the table and in the figure
PROBE_MEASURES = [("d_mean", "all steps", "all the demo's steps"),
                  ("d_end", "last 10 steps", "the demo's last 10 steps")]


def probe_bins(rows, column):
    """Mean `column` of one run's probe rows: with the own goals, then per SHIFT_BINS bin of the
    goal shift (NaN for an empty bin)."""
    cells = [np.mean([float(r[column]) for r in rows if r["goal_episode"] == "-1"])]
    shifted = [(float(r["goal_shift"]), float(r[column])) for r in rows if r["goal_episode"] != "-1"]
    for low, high in bins(SHIFT_BINS):
        ds = [d for shift, d in shifted if low <= shift < high]
        cells.append(np.mean(ds) if ds else np.nan)
    return cells


def probe_groups(by_demos, count):
    """[(label, {column: array [runs, bins]})] of the imitation groups at `count` demos, variants
    included (their D differs), whose runs all have a goal probe, for each of PROBE_MEASURES."""
    groups = []
    labels = by_demos.get(count, {})
    for label in ordered(l for l in labels if l.method in IMITATION):
        # eval_goal_probe: D along each demo with its own goal (goal_episode -1) and with each
        # evaluation episode's goal in its place
        probes = [evaluation_csv(r, "eval_goal_probe") for r in labels[label]]
        if all(p is not None for p in probes):
            groups.append((label, {c: np.array([probe_bins(p, c) for p in probes])
                                   for c, _, _ in PROBE_MEASURES}))
    return groups


def probe_bin_names():
    return ["own goal"] + bin_names(SHIFT_BINS)


def figure_goal_probe(task, by_demos, out):
    """D along the demonstrations (all steps; the last ones) with their own goal and with the
    evaluation episodes' goals in its place, against how far that goal is from their own (mean,
    std over runs, 10 demos)."""
    groups = probe_groups(by_demos, 10)
    if not groups:
        return False
    names = probe_bin_names()
    fig, axes = plt.subplots(1, len(PROBE_MEASURES), figsize=(11, 4), sharey=True)
    rows = []
    for ax, (column, steps, phrase) in zip(axes, PROBE_MEASURES):
        for label, cells in groups:
            ms, ss = nan_mean_std(cells[column])
            runs = len(cells[column])
            # a bin no run's goals fall in stays NaN: no point drawn, no CSV row
            ax.errorbar(np.arange(len(names)), ms, yerr=error_bars(ss), marker="o", capsize=3,
                        label=f"{label} ({runs} runs)")
            rows += [(label, steps, n, round(m, 6), round(s, 6), runs)
                     for n, m, s in zip(names, ms, ss) if not np.isnan(m)]
        ax.set_xticks(np.arange(len(names)), names)
        ax.set_xlabel("goal given to the demonstration: its own, or one this far from it")
        ax.set_title(f"D(s_t, g', a_t), mean over {phrase}")
        ax.grid(alpha=0.3)
    axes[0].legend()
    fig.suptitle(f"{task}, 10 demos: D on the demonstrations under other goals")
    save_figure(fig, out, ["group", "steps", "goal", "mean", "std", "runs"], rows)
    return True


def figure_goal_probe_demos(task, by_demos, out):
    """How much D falls from the demonstrations' own goal to goals more than the last SHIFT_BINS
    cut away (the goal probe's fall, all steps and the last ones), against the number of demos
    (mean, std over runs), when several counts have a probe."""
    counts = sorted(c for c in by_demos if c > 0)
    probed = {c: dict(probe_groups(by_demos, c)) for c in counts}
    counts = [c for c in counts if probed[c]]
    if len(counts) < 2:
        return False
    labels = ordered({l for c in counts for l in probed[c]})
    fig, axes = plt.subplots(1, len(PROBE_MEASURES), figsize=(11, 4), sharey=True)
    rows = []
    for ax, (column, steps, phrase) in zip(axes, PROBE_MEASURES):
        for label in labels:
            points = []
            for c in counts:
                # runs none of whose goals fell in the farthest bin have no fall
                cells = probed[c].get(label, {}).get(column)
                falls = [] if cells is None else cells[:, 0] - cells[:, -1]
                falls = [f for f in falls if not np.isnan(f)]
                if falls:
                    m, s = mean_std(falls)
                    points.append((c, m, s, len(falls)))
            xs, ms, ss, _ = (np.array(v) for v in zip(*points))
            ax.errorbar(xs, ms, yerr=error_bars(ss), marker="o", capsize=3, label=label)
            rows += [(label, steps, int(c), round(m, 6), round(s, 6), int(n))
                     for c, m, s, n in points]
        ax.set_xscale("log")
        ax.set_xticks(counts, [str(c) for c in counts])
        ax.set_xlabel("expert demonstrations")
        ax.set_title(f"fall of D over {phrase}", fontsize=10)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel(f"D with its own goal minus D with goals {bin_names(SHIFT_BINS)[-1]} away")
    axes[0].legend()
    fig.suptitle(f"{task}: how much D depends on the goal, against the number of demos")
    save_figure(fig, out, ["group", "steps", "num_demos", "mean", "std", "runs"], rows)
    return True


def goal_probe_lines(task, by_demos):
    """Markdown lines: per demo count, the goal probe's mean D per goal shift (mean +- std over
    runs) per imitation group and measure, and how much D falls from the own goal to the
    farthest shifts."""
    lines = []
    for count in sorted(c for c in by_demos if c > 0):
        lines += probe_table(task, count, probe_groups(by_demos, count))
    return lines


def probe_table(task, count, groups):
    """Markdown lines of goal_probe_lines for one demo count; empty without groups."""
    if not groups:
        return []
    names = probe_bin_names()
    lines = [f"### {task}, {count} demos: D on the demonstrations under other goals", "",
             "Each cell: D along a demonstration, mean over its steps (all, or the last 10), with "
             "its own goal or with an evaluation episode's goal this far from it in place (mean "
             "+- std over runs of each run's mean over its demos and the 100 goals); fall: own "
             "goal minus the farthest shift.", "",
             "| group | steps | runs | " + " | ".join(names) + " | fall |",
             "|---|---|---|" + "---|" * len(names) + "---|"]
    for column, steps, _ in PROBE_MEASURES:
        for label, cells in groups:
            lines.append(f"| {label} | {steps} | {len(cells[column])} | " +
                         " | ".join(probe_cells(cells[column])) + " |")
    return lines + [""]


def probe_cells(cells):
    """Table cells of probe_bins rows [runs, bins]: each bin's mean +- std over runs, then the fall
    from the own goal to the farthest shift."""
    return [mean_std_cell(c) for c in cells.T] + [mean_std_cell(cells[:, 0] - cells[:, -1])]
