"""Fig. 7: success at the end of training against the number of demos."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from figlib.runs import ordered  # noqa: E402
from figlib.stats import mean_std  # noqa: E402
from plot_curves import read_progress, save_figure  # noqa: E402
from summarise import eval_success  # noqa: E402


def figure_7(task, by_demos, out):
    """Success at the end of training (mean, std over seeds) against the number of demos: the
    100-episode evaluations of the last checkpoints when every run has one, else the last
    epoch's test episodes."""
    counts = sorted(c for c in by_demos if c > 0)
    if len(counts) < 2:
        return False
    labels = ordered({l for c in counts for l in by_demos[c] if not l.diffs})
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
