"""D along episodes: Fig. 6 (expert, successful and failed episodes, per timestep) and the table
of D at the end of the evaluation episodes."""
import collections
import functools
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figlib.runs import IMITATION, curve_groups, evaluation_csv, read_csv, seed_order  # noqa: E402
from figlib.stats import bin_names, bins, nan_mean_std  # noqa: E402
from plot_curves import save_figure  # noqa: E402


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
def eval_episodes(run):
    """The evaluation episodes in the run's eval_rewards as EvalEpisode, or None when it has
    none; read once per run."""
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
                mean, std = nan_mean_std(values)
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
