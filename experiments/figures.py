#!/usr/bin/python3
"""All figures and the summary table from a tree of committed cfgail run directories.

    figures.py [RESULTS_DIR] [--out FIGURES_DIR] [--summary SUMMARY.md]

Every folder under RESULTS_DIR (default results/) with a config.json and a progress.csv is a run.
Runs are grouped by their resolved config: task, number of demos, and a label made of the method
and the variant keys (VARIANT_KEYS: sigma and source of the counterfactuals, policy input,
reward, episodes and updates per cycle, batch size, bf16 matmuls, D's relabelling share and
mismatched negatives) that differ from their defaults. It writes, per task, into FIGURES_DIR
(default RESULTS_DIR/figures), each PNG with a CSV of what it plots:
  fig4_<task>.png      test success against env steps, the 10-demo groups (paper Fig. 4)
  fig5_<task>.png      distributions of D on expert, policy and counterfactual data (Fig. 5)
  fig6_<task>.png      D per timestep along an expert, a successful and a failed episode (Fig. 6),
                       of the first run, and as mean and std over all runs (over each run's
                       evaluation episodes when all have eval_rewards from `cfgail eval --rewards`)
  fig7_<task>.png      final success against the number of demos, when several counts ran (Fig. 7)
  cf_quality_<task>.png  |a' - expert(s, g')| of counterfactual actions, with and without abduction
  ablation_<task>.png  imitation variants (sigma, source, D's relabelling and mismatch) beside
                       the defaults, when they ran
  goal_probe_<task>.png  D along the demonstrations with their own goal and with other goals,
                       against how far those are (the runs' eval_goal_probe from `cfgail eval
                       --rewards`)
  goal_probe_demos_<task>.png  the goal probe's fall (own goal minus the farthest goals)
                       against the number of demos, when several counts have a probe
and SUMMARY.md (default RESULTS_DIR/SUMMARY.md) with one table per task and demo count, and one of
D at the end of the evaluation episodes, successful and failed by how far from the goal they end,
where the runs have eval_rewards, and one of the goal probe, where they have it; and per task one
of the goal probe of D refitted on finished runs' buffers (folders with a refit.json from
`cfgail refit-d`, e.g. results/refit-d/).
Running it twice gives the same files.
"""
import argparse
import collections
import csv
import functools
import gzip
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_curves import plot_groups, read_progress, save_figure  # noqa: E402
from summarise import eval_success, mean_std, summary_lines  # noqa: E402

# config keys that make a run a variant, with their defaults (train/config.h) and the methods
# they apply to; a run differing in one is labelled by it, e.g. 'cf-goalgail sigma=0.1'
IMITATION = ["goalgail", "cf-goalgail"]
VARIANT_KEYS = {
    "cf_sigma": ("sigma", 0.05, ["cf-goalgail"]),
    "cf_source": ("source", "policy", ["cf-goalgail"]),
    "policy_input": ("policy_input", "state-goal-motivator", ["cf-goalgail"]),
    "reward": ("reward", "log-d", IMITATION),
    "episodes_per_cycle": ("episodes_per_cycle", 2, IMITATION + ["her"]),
    "updates_per_cycle": ("updates_per_cycle", 40, IMITATION + ["her"]),
    "batch_size": ("batch_size", 256, IMITATION + ["her"]),
    "ddpg.bf16_matmul": ("bf16", False, IMITATION + ["her"]),
    "discriminator.relabel_p": ("d_relabel", 0.8, IMITATION),
    "discriminator.mismatch_p": ("d_mismatch", 0.0, IMITATION),
}
METHOD_ORDER = ["goalgail", "cf-goalgail", "her"]


def find_runs(root, skip):
    """Run directories under root (sorted), leaving out the folder `skip`."""
    runs = []
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if os.path.join(folder, d) != skip)
        if "config.json" in files and "progress.csv" in files:
            runs.append(folder)
    return runs


def config_value(config, dotted):
    """The value of a dotted key ('ddpg.bf16_matmul') in a nested config, None when absent."""
    for part in dotted.split("."):
        if not isinstance(config, dict) or part not in config:
            return None
        config = config[part]
    return config


def seed_order(runs):
    """The runs sorted by their config's seed (then name), so 'the first run' is the lowest seed."""
    def key(run):
        with open(os.path.join(run, "config.json")) as f:
            return (json.load(f).get("seed", 0), run)
    return sorted(runs, key=key)


def run_label(config):
    """The method plus the variant keys that differ from their defaults."""
    parts = [config["method"]]
    for key, (name, default, methods) in VARIANT_KEYS.items():
        value = config_value(config, key)
        if config["method"] in methods and value is not None and value != default:
            parts.append(f"{name}={json.dumps(value).strip(chr(34))}")
    return " ".join(parts)


def group_runs(runs):
    """{task: {num_demos: {label: [run, ...]}}} from each run's config.json."""
    groups = collections.defaultdict(lambda: collections.defaultdict(dict))
    for run in runs:
        with open(os.path.join(run, "config.json")) as f:
            config = json.load(f)
        demos = 0 if config["method"] == "her" else config["num_demos"]
        groups[config["env"]][demos].setdefault(run_label(config), []).append(run)
    return groups


def label_method(label):
    """The method a group label starts with ("cf-goalgail sigma=0.1" -> "cf-goalgail")."""
    return label.split(" ")[0]


def ordered(labels):
    """Labels with the base methods first (goalgail first: p-values are against it)."""
    def key(label):
        method = label_method(label)
        return (METHOD_ORDER.index(method) if method in METHOD_ORDER else 99, label)
    return sorted(labels, key=key)


def curve_groups(by_demos, count):
    """[(label, runs)] of the base methods at `count` demos, her (no demos) added."""
    base = [(l, r) for l, r in by_demos.get(count, {}).items() if " " not in l]
    base += [(l, r) for l, r in by_demos.get(0, {}).items()]
    return [(l, dict(base)[l]) for l in ordered(dict(base))]


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def reward_epochs(runs):
    """Epochs with D samples (rewards/epoch_<k>.csv) in every run, sorted."""
    sets = []
    for run in runs:
        folder = os.path.join(run, "rewards")
        names = os.listdir(folder) if os.path.isdir(folder) else []
        sets.append({int(n[6:-4]) for n in names if n.startswith("epoch_") and n.endswith(".csv")})
    return sorted(set.intersection(*sets)) if sets else []


def spread(values, count):
    """Up to `count` values spread evenly over the sorted list, first and last included."""
    if len(values) <= count:
        return values
    return [values[round(i * (len(values) - 1) / (count - 1))] for i in range(count)]


def figure_4(task, by_demos, out):
    """Test success against env steps of the 10-demo groups (and her)."""
    groups = curve_groups(by_demos, 10)
    if not groups:
        return False
    fig, ax = plt.subplots(figsize=(6, 4))
    rows = plot_groups(ax, groups, "test/success_rate")
    ax.set_title(f"{task}, 10 demos: test success (mean, std over seeds)")
    save_figure(fig, out, ["group", "env_steps", "mean", "std"], rows)
    return True


def figure_5(task, by_demos, out):
    """Histograms of D over [0, 1] pooled over seeds, one row of panels per method (10 demos)."""
    groups = [(l, r) for l, r in curve_groups(by_demos, 10) if l in IMITATION and reward_epochs(r)]
    if not groups:
        return False
    epochs = spread(reward_epochs([r for _, runs in groups for r in runs]), 4)
    fig, axes = plt.subplots(len(groups), len(epochs), figsize=(3 * len(epochs), 2.6 * len(groups)),
                             squeeze=False, sharex=True)
    bins = np.linspace(0.0, 1.0, 26)
    rows = []
    for i, (label, runs) in enumerate(groups):
        for j, epoch in enumerate(epochs):
            samples = collections.defaultdict(list)
            for run in runs:
                for row in read_csv(os.path.join(run, "rewards", f"epoch_{epoch}.csv")):
                    samples[row["source"]].append(float(row["d"]))
            ax = axes[i][j]
            for source in ("expert", "policy", "counterfactual"):
                if not samples.get(source):
                    continue
                density, _ = np.histogram(samples[source], bins=bins, density=True)
                ax.stairs(density, bins, label=source, fill=False)
                rows += [(label, epoch, source, round(lo, 4), round(d, 6))
                         for lo, d in zip(bins[:-1], density)]
            ax.set_title(f"{label}, epoch {epoch}", fontsize=9)
            ax.set_xlabel("D(s, g, a)")
        axes[i][0].set_ylabel("density")
        axes[i][0].legend(fontsize=8)
    fig.suptitle(f"{task}: discriminator output on expert, policy and counterfactual data")
    save_figure(fig, out, ["group", "epoch", "source", "bin_low", "density"], rows)
    return True


def trajectory_file(run):
    """(epoch, path) of the run's last trajectories_epoch_<k>.csv, or None."""
    folder = os.path.join(run, "rewards")
    if not os.path.isdir(folder):
        return None
    epochs = sorted(int(n[len("trajectories_epoch_"):-4]) for n in os.listdir(folder)
                    if n.startswith("trajectories_epoch_") and n.endswith(".csv"))
    return (epochs[-1], os.path.join(folder, f"trajectories_epoch_{epochs[-1]}.csv")) if epochs else None


# one evaluation episode of eval_rewards.csv: success (bool), d [T], distance (final, from the
# achieved to the desired goal), gripper [T] (the action's last component)
EvalEpisode = collections.namedtuple("EvalEpisode", "success d distance gripper")


@functools.lru_cache(maxsize=None)
def evaluation_csv(run, stem):
    """The rows of the run's <stem>.csv written by `cfgail eval --rewards` (results/ keeps it
    gzipped as <stem>.csv.gz), or None when it has neither; read once per run."""
    for name, opener in ((stem + ".csv.gz", gzip.open), (stem + ".csv", open)):
        path = os.path.join(run, name)
        if os.path.exists(path):
            with opener(path, "rt", newline="") as f:
                return list(csv.DictReader(f))
    return None


def eval_episodes(run):
    """The evaluation episodes in the run's eval_rewards as EvalEpisode, or None when it has
    none."""
    table = evaluation_csv(run, "eval_rewards")
    if table is None:
        return None
    rows = collections.defaultdict(list)
    for row in table:
        rows[row["episode"]].append(row)
    # the action's columns a0, a1, ...: the last one is the gripper's
    header = next(iter(rows.values()))[0] if rows else {}
    actions = [k for k in header if k[:1] == "a" and k[1:].isdigit()]
    return [EvalEpisode(r[0]["success"] == "1", [float(x["d"]) for x in r],
                        float(r[-1]["goal_distance"]),
                        [float(x[actions[-1]]) for x in r] if actions else [])
            for r in rows.values()]


def by_outcome(episodes):
    """{"success": [d [T] per episode], "failure": [...]} of EvalEpisodes."""
    return {kind: [e.d for e in episodes if e.success == (kind == "success")]
            for kind in ("success", "failure")}


def trajectory_series(path):
    """{kind: [(t, d), ...]} of one trajectories_epoch_<k>.csv (kinds: expert, success, failure)."""
    series = collections.defaultdict(list)
    for row in read_csv(path):
        series[row["kind"]].append((int(row["t"]), float(row["d"])))
    return series


def figure_6(task, by_demos, out):
    """D per timestep along the expert, success and failure episodes: top row, the episodes each
    method's first run (lowest seed) recorded at its last trajectory epoch; bottom row, the mean
    and std over the runs of each run's mean curve: over all its evaluation episodes of each
    outcome when every run has eval_rewards, else its one recorded episode of each."""
    panels = []
    for label, runs in curve_groups(by_demos, 10):
        files = [(r, trajectory_file(r)) for r in seed_order(runs)] if label in IMITATION else []
        files = [(r, f) for r, f in files if f is not None]
        if files:
            panels.append((label, files))
    if not panels:
        return False
    fig, axes = plt.subplots(2, len(panels), figsize=(5 * len(panels), 6.6), squeeze=False,
                             sharey=True, sharex=True)
    rows = []
    for col, (label, files) in enumerate(panels):
        (run, (epoch, path)) = files[0]
        top, bottom = axes[0][col], axes[1][col]
        first = trajectory_series(path)
        evaluated = [eval_episodes(r) for r, _ in files]
        use_eval = all(e is not None for e in evaluated)
        evaluated = [by_outcome(e) if use_eval else None for e in evaluated]
        # kind -> one mean curve [T] per run
        curves = collections.defaultdict(list)
        for (_, (_, p)), by_kind in zip(files, evaluated):
            recorded = trajectory_series(p)
            curves["expert"].append([d for _, d in sorted(recorded["expert"])])
            for kind in ("success", "failure"):
                if use_eval and by_kind[kind]:
                    steps = min(len(e) for e in by_kind[kind])
                    curves[kind].append(list(np.mean([e[:steps] for e in by_kind[kind]], axis=0)))
                elif not use_eval and kind in recorded:
                    curves[kind].append([d for _, d in sorted(recorded[kind])])
        name = os.path.basename(run)
        source = "evaluation episodes" if use_eval else "last epoch"
        for kind in ("expert", "success", "failure"):
            if kind in first:
                t, d = zip(*first[kind])
                top.plot(t, d, label=f"{kind} episode")
                rows += [(label, f"{name} epoch {epoch}", kind, ti, di, "", 1)
                         for ti, di in first[kind]]
            if curves[kind]:
                steps = min(len(v) for v in curves[kind])
                values = np.array([v[:steps] for v in curves[kind]])
                mean, std = values.mean(axis=0), values.std(axis=0)
                bottom.plot(range(steps), mean, label=f"{kind} (runs={len(values)})")
                bottom.fill_between(range(steps), mean - std, mean + std, alpha=0.2)
                rows += [(label, f"all runs, {source}", kind, ti, round(m, 6), round(sd, 6),
                          len(values)) for ti, (m, sd) in enumerate(zip(mean, std))]
        top.set_title(f"{label}, {name}, epoch {epoch}", fontsize=9)
        per_run = sorted({len(b["success"]) + len(b["failure"]) for b in evaluated}) if use_eval \
            else [1]
        kind_of = "evaluation" if use_eval else "recorded"
        bottom.set_title(f"{label}: {len(files)} runs x {'/'.join(map(str, per_run))} {kind_of} "
                         "episodes (mean, std over runs)", fontsize=9)
        bottom.set_xlabel("timestep")
        for ax in (top, bottom):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("D(s_t, g, a_t)")
    fig.suptitle(f"{task}: discriminator output along trajectories")
    save_figure(fig, out, ["group", "episodes", "kind", "t", "d", "d_std", "n"], rows)
    return True


def figure_7(task, by_demos, out):
    """Success at the end of training (mean, std over seeds) against the number of demos: the
    100-episode evaluations of the last checkpoints when every run has one, else the last
    epoch's test episodes."""
    counts = sorted(c for c in by_demos if c > 0)
    if len(counts) < 2:
        return False
    labels = ordered({l for c in counts for l in by_demos[c] if " " not in l})
    runs = [r for c in counts for l in labels for r in by_demos[c].get(l, [])]
    last = {r: read_progress(r)[-1] for r in runs}
    evaluated = {r: eval_success(r, int(last[r]["epoch"])) for r in runs}
    use_eval = all(evaluated.values())
    final = {r: evaluated[r][0] if use_eval else last[r]["test/success_rate"] for r in runs}
    fig, ax = plt.subplots(figsize=(6, 4))
    rows = []
    for label in labels:
        points = []
        for c in counts:
            group = by_demos[c].get(label)
            if group:
                m, s = mean_std([final[r] for r in group])
                points.append((c, m, s, len(group)))
        xs, ms, ss, ns = (np.array(v) for v in zip(*points))
        ax.errorbar(xs, ms, yerr=ss, marker="o", capsize=3, label=label)
        rows += [(label, int(c), round(m, 6), round(s, 6), int(n)) for c, m, s, n in points]
    ax.set_xscale("log")
    ax.set_xticks(counts, [str(c) for c in counts])
    ax.set_xlabel("expert demonstrations")
    episodes = sorted({e[1] for e in evaluated.values()}) if use_eval else []
    ax.set_ylabel(f"evaluated success ({'/'.join(map(str, episodes))} episodes)" if use_eval
                  else "final test success")
    ax.set_title(f"{task}: success at the end of training")
    ax.grid(alpha=0.3)
    ax.legend()
    save_figure(fig, out, ["group", "num_demos", "mean", "std", "runs"], rows)
    return True


def figure_cf_quality(task, by_demos, out):
    """Counterfactual action error over training: abduction (eq. 6), no abduction, random."""
    runs = by_demos.get(10, {}).get("cf-goalgail")
    if not runs or "cf/err_cf" not in read_progress(runs[0])[-1]:
        return False
    fig, ax = plt.subplots(figsize=(6, 4))
    rows = []
    for column, name in (("cf/err_cf", "a' = pi(e_m(s, g', e_u(s, g, a))) (eq. 6)"),
                         ("cf/err_plain", "pi(e_m(s, g', mu_u*)), no abduction"),
                         ("cf/err_random", "random action")):
        rows += plot_groups(ax, [(name, runs)], column)
    ax.set_ylabel("|a - expert(s, g')|")
    ax.set_title(f"{task}: counterfactual action error (cf-goalgail)")
    save_figure(fig, out, ["group", "env_steps", "mean", "std"], rows)
    return True


def figure_ablation(task, by_demos, out):
    """Variants of the imitation methods beside their defaults, 10 demos."""
    labels = by_demos.get(10, {})
    variants = [l for l in labels if " " in l and label_method(l) in IMITATION]
    if not variants:
        return False
    groups = [(l, labels[l]) for l in ordered(labels) if l in variants or l in IMITATION]
    fig, ax = plt.subplots(figsize=(6, 4))
    rows = plot_groups(ax, groups, "test/success_rate")
    ax.set_title(f"{task}: ablations, 10 demos")
    save_figure(fig, out, ["group", "env_steps", "mean", "std"], rows)
    return True


# goal shifts |g' - g| that split the goal-sensitivity probe's rows
SHIFT_BINS = [0.05, 0.1, 0.2, 0.3]


def bins(cuts):
    """[(low, high)] of the bins that `cuts` (ascending) make of [0, inf)."""
    edges = [0.0] + cuts + [np.inf]
    return list(zip(edges[:-1], edges[1:]))


def bin_names(cuts):
    """'0-0.05', ..., '> 0.3': the names of bins(cuts)."""
    return [f"{a:g}-{b:g}" if b < np.inf else f"> {a:g}" for a, b in bins(cuts)]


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
    for label in ordered(l for l in labels if label_method(l) in IMITATION):
        # eval_goal_probe: D along each demo with its own goal (goal_episode -1) and with each
        # evaluation episode's goal in its place
        probes = [evaluation_csv(r, "eval_goal_probe") for r in labels[label]]
        if all(p is not None for p in probes):
            groups.append((label, {c: np.array([probe_bins(p, c) for p in probes])
                                   for c, _, _ in PROBE_MEASURES}))
    return groups


def probe_bin_names():
    return ["own goal"] + bin_names(SHIFT_BINS)


def mean_std_cell(values):
    """'mean +- std' of values over runs, '-' when none has a value."""
    values = np.asarray(values)
    return "-" if np.isnan(values).all() else "%.2f +- %.2f" % (np.nanmean(values),
                                                                 np.nanstd(values))


def nan_mean_std(cells):
    """Mean and std over runs (axis 0) of each bin, NaN where no run has a value."""
    filled = ~np.isnan(cells).all(axis=0)
    ms, ss = np.full(cells.shape[1], np.nan), np.full(cells.shape[1], np.nan)
    ms[filled] = np.nanmean(cells[:, filled], axis=0)
    ss[filled] = np.nanstd(cells[:, filled], axis=0)
    return ms, ss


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
            ax.errorbar(np.arange(len(names)), ms, yerr=ss, marker="o", capsize=3,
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
            ax.errorbar(xs, ms, yerr=ss, marker="o", capsize=3, label=label)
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


def find_refits(root):
    """Folders under root with a refit.json (`cfgail refit-d`), sorted."""
    return sorted(folder for folder, _, files in os.walk(root) if "refit.json" in files)


# a group of refits: task, demos probed, method, D's relabel_p and mismatch_p, refit cycles
RefitKey = collections.namedtuple("RefitKey",
                                  "env demos method relabel_p mismatch_p cycles")


def refit_lines(refits):
    """Markdown lines: per task and number of demos (the demos its probe scores), the goal probe
    of D refitted alone on finished runs' frozen buffers (`cfgail refit-d`), per method, D
    relabelling share, share of mismatched negatives and refit cycles (mean +- std over runs).
    Empty without refits."""
    groups = collections.defaultdict(list)
    for folder in refits:
        with open(os.path.join(folder, "refit.json")) as f:
            r = json.load(f)
        demos = len({row["demo"] for row in evaluation_csv(folder, "eval_goal_probe")})
        d = r["discriminator"]
        key = RefitKey(r["env"], demos, r["method"], d["relabel_p"], d.get("mismatch_p", 0.0),
                       r["cycles"])
        groups[key].append((folder, r["last_cycle"]["gail/accuracy"]))
    names = probe_bin_names()
    lines = []
    for task, demos in sorted({(k.env, k.demos) for k in groups}):
        keys = sorted((k for k in groups if (k.env, k.demos) == (task, demos)),
                      key=lambda k: (METHOD_ORDER.index(k.method), -k.relabel_p, k.mismatch_p,
                                     k.cycles))
        lines += [f"### {task}, {demos} demos: D refitted alone on the frozen buffers of finished "
                  "runs", "",
                  "A fresh D trained for the given cycles on each run's final policy and expert "
                  "buffers (policy, SCM and normalisers frozen) with D's relabelling share and "
                  "share of goal-mismatched expert negatives as given, then probed as above; "
                  "accuracy: D's on its last cycle's batches.", "",
                  "| method | D relabel_p | D mismatch_p | cycles | steps | runs | accuracy | " +
                  " | ".join(names) + " | fall |",
                  "|---|---|---|---|---|---|---|" + "---|" * len(names) + "---|"]
        for column, steps, _ in PROBE_MEASURES:
            for key in keys:
                folders = [f for f, _ in groups[key]]
                cells = np.array([probe_bins(evaluation_csv(f, "eval_goal_probe"), column)
                                  for f in folders])
                accuracy = mean_std_cell([a for _, a in groups[key]])
                lines.append(f"| {key.method} | {key.relabel_p:g} | {key.mismatch_p:g} | "
                             f"{key.cycles} | {steps} | {len(folders)} | {accuracy} | " +
                             " | ".join(probe_cells(cells)) + " |")
        lines.append("")
    return lines


# the figures of a task: file stem and the function drawing it (False: no data for it)
FIGURES = [("fig4", figure_4), ("fig5", figure_5), ("fig6", figure_6), ("fig7", figure_7),
           ("cf_quality", figure_cf_quality), ("ablation", figure_ablation),
           ("goal_probe", figure_goal_probe), ("goal_probe_demos", figure_goal_probe_demos)]


def summary_tables(task, by_demos):
    """Markdown lines: one table per demo count; her (no demos) joins the 10-demo table, or
    stands alone when there is none."""
    lines = []
    for count in sorted(by_demos):
        if count == 0 and 10 in by_demos:
            continue
        groups = [(l, by_demos[count][l]) for l in ordered(by_demos[count])]
        if count == 10:
            groups += [(l, by_demos[0][l]) for l in ordered(by_demos.get(0, {}))]
        lines += [f"## {task}, {count} demos" if count else f"## {task}, no demos", ""]
        lines += summary_lines(groups) + [""]
    return lines


# final distances to the goal that split failed episodes (success: below the 0.05 threshold)
DISTANCE_BINS = [0.05, 0.1, 0.2]


def end_reward_lines(task, by_demos, last=10):
    """Markdown lines: per 10-demo imitation group whose runs all have eval_rewards, D and the
    gripper command averaged over the last `last` steps of the evaluation episodes of all runs,
    for successful episodes and for failed ones by how far from the goal they end, and in how many
    runs the failed episodes end with the higher D. Empty when no group has them."""
    names = [f"successful (< {DISTANCE_BINS[0]:g} from the goal)"] + \
        [f"failed, {n}" for n in bin_names(DISTANCE_BINS)[1:]]
    table = []
    for label, runs in curve_groups(by_demos, 10):
        evaluated = [eval_episodes(r) for r in runs] if label in IMITATION else [None]
        if any(e is None for e in evaluated):
            continue
        cells = []
        for low, high in bins(DISTANCE_BINS):
            ends = [(np.mean(e.d[-last:]), np.mean(e.gripper[-last:]) if e.gripper else np.nan)
                    for episodes in evaluated for e in episodes if low <= e.distance < high]
            cells.append("-" if not ends else "%.2f (%d, %+.2f)" % (
                np.mean([d for d, _ in ends]), len(ends), np.mean([g for _, g in ends])))
        # per run: do its failed episodes end with a higher mean D than its successful ones?
        outcomes = [by_outcome(e) for e in evaluated]
        pairs = [[np.mean([np.mean(d[-last:]) for d in o[k]]) for k in ("success", "failure")]
                 for o in outcomes if all(o.values())]
        table.append(f"| {label} | {len(runs)} | " + " | ".join(cells) +
                     f" | {sum(f > s for s, f in pairs)} of {len(pairs)} |")
    if not table:
        return []
    return [f"### {task}, 10 demos: D at the end of the evaluation episodes", "",
            f"Each cell: D over an episode's last {last} steps, mean over the episodes of all runs "
            "(episodes, mean gripper command over the same steps), by where the episode ends.", "",
            "| group | runs | " + " | ".join(names) + " | runs where failed episodes end higher |",
            "|---|---|" + "---|" * len(names) + "---|"] + table + [""]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="?", default="results", help="tree of run directories")
    parser.add_argument("--out", help="figure folder (default RESULTS/figures)")
    parser.add_argument("--summary", help="summary file (default RESULTS/SUMMARY.md)")
    args = parser.parse_args()
    out_dir = args.out or os.path.join(args.results, "figures")
    summary_path = args.summary or os.path.join(args.results, "SUMMARY.md")
    runs = find_runs(args.results, os.path.normpath(out_dir))
    if not runs:
        sys.exit(f"figures: no run directories (config.json + progress.csv) under {args.results}")
    os.makedirs(out_dir, exist_ok=True)
    summary = ["# Summary of the committed runs", "",
               f"Made by `experiments/figures.py {args.results}` from {len(runs)} run "
               "directories. Final success: the last epoch's test episodes; evaluated success: "
               "`cfgail eval` of the last checkpoint; p: Welch's t-test against the table's first "
               "group; steps to 0.5 / 0.9: where the mean curve first reaches them.", ""]
    made = []
    for task, by_demos in sorted(group_runs(runs).items()):
        summary += summary_tables(task, by_demos) + end_reward_lines(task, by_demos) + \
            goal_probe_lines(task, by_demos)
        slug = task.replace("Fetch", "").lower()
        for stem, draw in FIGURES:
            name = f"{stem}_{slug}.png"
            if draw(task, by_demos, os.path.join(out_dir, name)):
                made.append(name)
    summary += refit_lines(find_refits(args.results))
    where = os.path.dirname(os.path.abspath(summary_path))
    summary += ["## Figures", ""] + [
        f"- [{m}]({os.path.relpath(os.path.join(os.path.abspath(out_dir), m), where)})" for m in made]
    with open(summary_path, "w") as f:
        f.write("\n".join(summary) + "\n")
    print(f"figures: {len(runs)} runs -> {summary_path}, {len(made)} figures in {out_dir}")


if __name__ == "__main__":
    main()
