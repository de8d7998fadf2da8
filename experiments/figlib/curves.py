"""Figures of progress.csv columns against env steps: Fig. 4, the counterfactual action error,
the ablations and the runs trained on towards convergence."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figlib.runs import BF16, IMITATION, curve_groups, longer_groups, ordered  # noqa: E402
from plot_curves import plot_groups, read_progress, save_figure  # noqa: E402

# the test success column of progress.csv and its name on an axis
SUCCESS = ("test/success_rate", "test success rate")
CURVE_HEADER = ["group", "env_steps", "mean", "std"]


def figure_4(task, by_demos, out):
    """Test success against env steps of the 10-demo groups; her (no demos), which trains for
    longer, in a panel of its own so it does not stretch the imitation methods' axis."""
    groups = curve_groups(by_demos, 10)
    panels = [p for p in ([g for g in groups if g[0].method != "her"],
                          [g for g in groups if g[0].method == "her"]) if p]
    if not panels:
        return False
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 4), squeeze=False)
    rows = []
    for ax, panel in zip(axes[0], panels):
        rows += plot_groups(ax, panel, *SUCCESS)
        ax.set_title("her (environment reward, no demos)" if panel[0][0].method == "her" else
                     "imitation methods, 10 demos", fontsize=10)
    fig.suptitle(f"{task}: test success (mean, sample std over seeds)")
    save_figure(fig, out, CURVE_HEADER, rows)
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
        rows += plot_groups(ax, [(name, runs)], column, "|a - expert(s, g')|")
    ax.set_title(f"{task}: counterfactual action error (cf-goalgail)")
    save_figure(fig, out, CURVE_HEADER, rows)
    return True


def success_figure(groups, title, out):
    """One panel of the test success of [(label, runs)] groups under title, saved to out."""
    fig, ax = plt.subplots(figsize=(6, 4))
    rows = plot_groups(ax, groups, *SUCCESS)
    ax.set_title(title)
    save_figure(fig, out, CURVE_HEADER, rows)
    return True


def figure_ablation(task, by_demos, out):
    """Variants of the imitation methods beside their defaults, 10 demos (the runs trained for
    longer, the bf16 runs and a preset's runs have figures of their own)."""
    labels = by_demos.get(10, {})
    longer = dict(longer_groups(by_demos, 10))
    variants = [l for l in labels if l.diffs and l.method in IMITATION and l not in longer
                and l.diffs != BF16 and "preset" not in l.diffs]
    if not variants:
        return False
    groups = [(l, labels[l]) for l in ordered(labels) if l in variants or l in IMITATION]
    return success_figure(groups, f"{task}: ablations, 10 demos", out)


def figure_presets(task, by_demos, out):
    """Test success of the runs of each preset (cfgail train --preset) beside the imitation
    methods' usual runs, 10 demos."""
    labels = by_demos.get(10, {})
    presets = [l for l in labels if "preset" in l.diffs]
    if not presets:
        return False
    groups = [(l, labels[l]) for l in ordered(labels) if l in presets or l in IMITATION]
    return success_figure(groups, f"{task}: preset bases beside cfgail's, 10 demos", out)


def figure_converge(task, by_demos, out):
    """Test success of the 10-demo runs trained on towards convergence (more epochs than their
    method's usual runs), per method."""
    groups = longer_groups(by_demos, 10)
    if not groups:
        return False
    epochs = "/".join(sorted({l.diffs["epochs"] for l, _ in groups}, key=int))
    return success_figure(groups, f"{task}, 10 demos, {epochs} epochs", out)
