"""bf16 against float32: per method, the runs with every network's hidden-layer products in
bfloat16 (`--set bf16=true`) beside the method's float32 runs of the same seeds (same evaluation
goals; the table says how many pairs trained on different demos), paired by seed: final success
and learning speed, and their learning curves. Not their wall times: the runs trained on
different machines and beside different loads (experiments/bf16_timing.sh and `cfgail bench
update` time the two under the same load)."""
from figlib.claims import auc_measure, claim_row, final_measure
from figlib.curves import success_figure
from figlib.runs import BF16, IMITATION, group_of
from figlib.stats import ALPHA, POWER


def bf16_lines(task, by_demos):
    """Markdown lines: the table of bf16 against float32 per method; empty without bf16 runs."""
    rows = []
    for count, labels in sorted(by_demos.items()):
        for label, runs in sorted(labels.items()):
            base = group_of(labels, label.method, {})
            if label.diffs != BF16 or not base:
                continue
            first, second = (f"{label.method} bf16", runs), (f"{label.method} float32", base)
            for claim, sign, measure in [
                    ("bf16 learns as float32 does: final success", 0, final_measure),
                    ("bf16 learns as float32 does: learning speed", 0, auc_measure)]:
                rows.append(claim_row(f"{count} demos: {claim}", sign, measure(runs, base),
                                      (first, second)))
    if not rows:
        return []
    return [f"### {task}: bf16 against float32", "",
            f"As the claims table: mean +- sample std (runs), the difference bf16 minus float32 "
            f"with its {1 - ALPHA:.0%} confidence interval, paired by seed; for 'learns as "
            f"float32 does' the verdict says whether a difference showed, and the smallest "
            f"difference the seeds detect with {POWER:.0%} power.", "",
            f"| claim | measure | first | second | difference, {1 - ALPHA:.0%} CI | paired p | "
            "Welch p | detectable | verdict |",
            "|---|---|---|---|---|---|---|---|---|"] + rows + [""]


def figure_bf16(task, by_demos, out):
    """Test success of each imitation method's 10-demo runs in float32 and in bf16, where both
    ran."""
    labels = by_demos.get(10, {})
    groups = []
    for method in IMITATION:
        base, bf16 = group_of(labels, method, {}), group_of(labels, method, BF16)
        if base and bf16:
            groups += [(f"{method} float32", base), (f"{method} bf16", bf16)]
    if not groups:
        return False
    return success_figure(groups, f"{task}, 10 demos: float32 and bf16=true", out)
