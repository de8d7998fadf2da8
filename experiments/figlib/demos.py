"""Fig. 7: success at the end of training against the number of demos."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figlib.runs import final_success, longer_groups, ordered  # noqa: E402
from figlib.stats import mean_std  # noqa: E402
from plot_curves import error_bars, save_figure  # noqa: E402


def figure_7(task, by_demos, out):
    """Success at the end of training (mean, sample std over seeds) against the number of demos
    (final_success: evaluated when every run is), and where 10-demo runs were trained on towards
    convergence, their success as a point of its own with its number of runs."""
    counts = sorted(c for c in by_demos if c > 0)
    if len(counts) < 2:
        return False
    labels = ordered({l for c in counts for l in by_demos[c] if not l.diffs})
    longer = longer_groups(by_demos, 10)
    runs = [r for c in counts for l in labels for r in by_demos[c].get(l, [])]
    final, measure = final_success(runs + [r for _, group in longer for r in group])
    fig, ax = plt.subplots(figsize=(6, 4))
    rows, colour = [], {}
    for label in labels:
        points = []
        for c in counts:
            group = by_demos[c].get(label)
            if group:
                m, s = mean_std([final[r] for r in group])
                points.append((c, m, s, len(group)))
        xs, ms, ss, ns = (np.array(v) for v in zip(*points))
        line = ax.errorbar(xs, ms, yerr=error_bars(ss), marker="o", capsize=3, label=label)
        colour[label.method] = line[0].get_color()
        rows += [(label, int(c), round(m, 6), round(s, 6), int(n)) for c, m, s, n in points]
    # the converged 10-demo point: a star in its method's colour, its number of runs in the
    # legend (the lines' points are means over the seeds of each count)
    for label, group in longer:
        m, s = mean_std([final[r] for r in group])
        ax.errorbar([10], [m], yerr=error_bars([s]), marker="*", markersize=12, capsize=3,
                    linestyle="none", color=colour.get(label.method),
                    label=f"{label.method}, 10 demos, {label.diffs['epochs']} epochs "
                          f"(convergence runs, n = {len(group)})")
        rows.append((label, 10, round(m, 6), round(s, 6), len(group)))
    ax.set_xscale("log")
    ax.set_xticks(counts, [str(c) for c in counts])
    ax.set_xlabel("expert demonstrations")
    ax.set_ylabel(measure)
    ax.set_title(f"{task}: success at the end of training")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, out, ["group", "num_demos", "mean", "std", "runs"], rows)
    return True
