"""Fig. 5: the distributions of D on expert, policy and counterfactual samples (the runs'
rewards/samples.csv.gz)."""
import collections
import csv
import functools
import gzip
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figlib.runs import IMITATION, curve_groups  # noqa: E402
from plot_curves import save_figure  # noqa: E402


@functools.lru_cache(maxsize=None)
def reward_samples(run):
    """{epoch: {source: [d, ...]}} of the run's rewards/samples.csv.gz (epoch,source,d: D on the
    expert, policy and counterfactual samples of each epoch), {} without one; read once per
    run."""
    samples = collections.defaultdict(lambda: collections.defaultdict(list))
    path = os.path.join(run, "rewards", "samples.csv.gz")
    if os.path.exists(path):
        with gzip.open(path, "rt", newline="") as f:
            rows = csv.reader(f)
            next(rows)
            for epoch, source, d in rows:
                samples[int(epoch)][source].append(float(d))
    return {epoch: dict(by_source) for epoch, by_source in samples.items()}


def reward_epochs(runs):
    """Epochs with D samples in every run, sorted."""
    sets = [set(reward_samples(run)) for run in runs]
    return sorted(set.intersection(*sets)) if sets else []


def spread(values, count):
    """Up to `count` values spread evenly over the sorted list, first and last included."""
    if len(values) <= count:
        return values
    return [values[round(i * (len(values) - 1) / (count - 1))] for i in range(count)]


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
                for source, ds in reward_samples(run)[epoch].items():
                    samples[source] += ds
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
