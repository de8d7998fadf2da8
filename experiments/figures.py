#!/usr/bin/python3
"""All figures and the summary table from a tree of committed cfgail run directories.

    figures.py [RESULTS_DIR] [--out FIGURES_DIR] [--summary SUMMARY.md]

Every folder under RESULTS_DIR (default results/) with a config.json and a progress.csv is a run.
Runs are grouped by their resolved config: task, number of demos, and a label made of the method
and the config keys (dotted where nested; scm.cf_* read as cf_*) in which a run differs from the
value most of its method's runs hold, e.g. 'cf-goalgail cf_sigma=0.1'; a run of a preset is
labelled by it and compared with its method's runs of that preset ('cf-goalgail cf_source=expert
preset=goalgail-authors'). It writes, per task,
into FIGURES_DIR (default RESULTS_DIR/figures), each PNG with a CSV of what it plots:
  fig4_<task>.png      test success against env steps, the 10-demo groups (paper Fig. 4), her in
                       a panel of its own
  fig5_<task>.png      distributions of D on expert, policy and counterfactual data (Fig. 5)
  fig6_<task>.png      D per timestep along an expert, a successful and a failed episode (Fig. 6),
                       of the first run, and as mean and sample std over all runs (over each run's
                       evaluation episodes when all have eval_rewards from `cfgail eval --rewards`)
  fig7_<task>.png      final success against the number of demos, when several counts ran (Fig. 7),
                       with the 10-demo runs trained on towards convergence as a point of their own
  cf_quality_<task>.png  |a' - expert(s, g')| of counterfactual actions, with and without abduction
  ablation_<task>.png  imitation variants (sigma, source, D's relabelling and mismatch) beside
                       the defaults, when they ran
  goal_probe_<task>.png  D along the demonstrations with their own goal and with other goals,
                       against how far those are (the runs' eval_goal_probe from `cfgail eval
                       --rewards`)
  goal_probe_demos_<task>.png  the goal probe's fall (own goal minus the farthest goals)
                       against the number of demos, when several counts have a probe
  converge_<task>.png  test success of the 10-demo runs that differ from their method's usual
                       runs in the number of epochs alone (trained on towards convergence)
  bf16_<task>.png      test success of each imitation method's 10-demo runs in float32 and with
                       `--set bf16=true`, where both ran
  presets_<task>.png   test success of the 10-demo runs of each preset (`cfgail train --preset`,
                       labelled 'preset=NAME') beside the imitation methods' usual runs
and SUMMARY.md (default RESULTS_DIR/SUMMARY.md) with one table per task and demo count, one of the
paper's claims (Fig. 4-7 and the expert as counterfactual source: both sides' numbers, Welch's and
the paired test by seed, the confidence interval of the difference, the smallest detectable
difference, a verdict; then how many success tests all these tables hold and which survive
Holm's correction), one of the runs trained on towards convergence (whether each curve still
rises over its last 30 epochs, and whether their first epochs repeat the usual runs of their
seeds), one of bf16 against float32 where runs with `--set bf16=true` ran, one of D at the end of
the evaluation episodes, successful and failed by how far from the goal they end, where the runs
have eval_rewards, and one of the goal probe, where they have it; and per task one of the goal
probe of D refitted on finished runs' buffers (folders with a refit.json from `cfgail refit-d`,
e.g. results/refit-d/).
Running it twice gives the same files.
"""
import argparse
import os
import sys

from figlib import claims, convergence, curves, demos, episodes, precision, probe, refits, rewards
from figlib.runs import find_runs, group_runs, ordered
from summarise import summary_lines

# the figures of a task: file stem and the function drawing it (False: no data for it)
FIGURES = [("fig4", curves.figure_4), ("fig5", rewards.figure_5), ("fig6", episodes.figure_6),
           ("fig7", demos.figure_7), ("cf_quality", curves.figure_cf_quality),
           ("ablation", curves.figure_ablation), ("goal_probe", probe.figure_goal_probe),
           ("goal_probe_demos", probe.figure_goal_probe_demos),
           ("converge", curves.figure_converge), ("bf16", precision.figure_bf16),
           ("presets", curves.figure_presets)]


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
               "directories. Everywhere \"a +- s\" is the mean and the sample standard deviation "
               "(ddof 1) over runs; a cell of one run gives its value alone. Final success: the "
               "last epoch's test episodes; evaluated success: `cfgail eval` of the last "
               "checkpoint; p: Welch's t-test against the table's first group; steps to 0.5 / "
               "0.9: where the mean curve first reaches them.", ""]
    made, claim_tables = [], []
    for task, by_demos in sorted(group_runs(runs).items()):
        task_claims = claims.claim_lines(task, by_demos)
        claim_tables += task_claims
        summary += summary_tables(task, by_demos) + task_claims + \
            convergence.convergence_lines(task, by_demos) + \
            precision.bf16_lines(task, by_demos) + episodes.end_reward_lines(task, by_demos) + \
            probe.goal_probe_lines(task, by_demos)
        slug = task.replace("Fetch", "").lower()
        for stem, draw in FIGURES:
            name = f"{stem}_{slug}.png"
            if draw(task, by_demos, os.path.join(out_dir, name)):
                made.append(name)
    summary += claims.multiplicity_lines(claim_tables)
    summary += refits.refit_lines(refits.find_refits(args.results))
    where = os.path.dirname(os.path.abspath(summary_path))
    summary += ["## Figures", ""] + [
        f"- [{m}]({os.path.relpath(os.path.join(os.path.abspath(out_dir), m), where)})" for m in made]
    with open(summary_path, "w") as f:
        f.write("\n".join(summary) + "\n")
    print(f"figures: {len(runs)} runs -> {summary_path}, {len(made)} figures in {out_dir}")


if __name__ == "__main__":
    main()
