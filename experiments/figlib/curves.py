"""Figures of progress.csv columns against env steps: Fig. 4, the counterfactual action error
and the ablations."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from figlib.runs import IMITATION, curve_groups, ordered  # noqa: E402
from plot_curves import plot_groups, read_progress, save_figure  # noqa: E402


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
    variants = [l for l in labels if l.diffs and l.method in IMITATION]
    if not variants:
        return False
    groups = [(l, labels[l]) for l in ordered(labels) if l in variants or l in IMITATION]
    fig, ax = plt.subplots(figsize=(6, 4))
    rows = plot_groups(ax, groups, "test/success_rate")
    ax.set_title(f"{task}: ablations, 10 demos")
    save_figure(fig, out, ["group", "env_steps", "mean", "std"], rows)
    return True
