"""Refits of D alone on finished runs' frozen buffers (folders with a refit.json from `cfgail
refit-d`), probed like the runs' D."""
import collections
import json
import os

import numpy as np

from figlib.probe import PROBE_MEASURES, probe_bin_names, probe_bins, probe_cells
from figlib.runs import METHOD_ORDER, evaluation_csv
from figlib.stats import mean_std_cell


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
