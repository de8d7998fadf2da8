"""bf16 against float32: per method, the runs with every network's hidden-layer products in
bfloat16 (`--set bf16=true`) beside the method's float32 runs of the same seeds (same demos and
evaluation goals), paired by seed: final success, learning speed and wall time."""
import json

from figlib.claims import auc_measure, claim_row, final_measure
from figlib.stats import ALPHA, POWER
from plot_curves import read_progress

# the keys `bf16=true` sets
BF16 = {"ddpg.bf16_matmul": json.dumps(True), "discriminator.bf16_matmul": json.dumps(True),
        "scm.bf16_matmul": json.dumps(True)}


def wall_measure(a, b):
    """Each run's wall time in minutes at the last epoch all runs of a and b have."""
    tables = {r: read_progress(r) for r in a + b}
    epochs = min(len(t) for t in tables.values())
    wall = {r: t[epochs - 1]["wall_s"] / 60 for r, t in tables.items()}
    return [wall[r] for r in a], [wall[r] for r in b], f"wall minutes at epoch {epochs}"


def bf16_lines(task, by_demos):
    """Markdown lines: the table of bf16 against float32 per method; empty without bf16 runs."""
    rows = []
    for count, labels in sorted(by_demos.items()):
        for label, runs in sorted(labels.items()):
            base = [(l, r) for l, r in labels.items() if l.method == label.method and not l.diffs]
            if label.diffs != BF16 or not base:
                continue
            first, second = (f"{label.method} bf16", runs), (f"{label.method} float32", base[0][1])
            for claim, sign, measure in [
                    ("bf16 learns as float32 does: final success", 0, final_measure),
                    ("bf16 learns as float32 does: learning speed", 0, auc_measure),
                    ("bf16 trains faster (wall time; the cores' load differs between runs)", -1,
                     wall_measure)]:
                rows.append(claim_row(f"{count} demos: {claim}", sign, measure(runs, base[0][1]),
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
