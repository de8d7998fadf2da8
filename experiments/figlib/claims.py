"""The paper's claims, one table row each: our numbers on both sides (mean +- sample std, runs),
Welch's test and the paired test by seed (runs of one seed share their evaluation goals, and
their demos where both recorded them the same way: demos_source), the confidence interval of the
mean difference, the smallest difference the seeds detect with the power stats.POWER, and a
verdict."""
import json
import math
import os

import numpy as np

from figlib.episodes import eval_episodes
from figlib.rewards import reward_epochs, reward_samples
from figlib.runs import final_success, group_of, longer_groups, read_config
from figlib.stats import ALPHA, POWER, mean_std_text, paired, welch
from plot_curves import read_progress


def by_seed(values):
    """{seed: value} of {run: value}."""
    return {read_config(r)["seed"]: v for r, v in values.items()}


def final_measure(a, b):
    """Success at the end of training of runs a and b (final_success over both), and its name."""
    final, name = final_success(a + b)
    return [final[r] for r in a], [final[r] for r in b], name


def auc_measure(a, b):
    """Each run's mean test success over the epochs all runs of a and b have (the area under its
    learning curve: the higher, the faster it learnt)."""
    tables = {r: read_progress(r) for r in a + b}
    epochs = min(len(t) for t in tables.values())
    auc = {r: np.mean([row["test/success_rate"] for row in t[:epochs]]) for r, t in tables.items()}
    return [auc[r] for r in a], [auc[r] for r in b], f"mean test success over {epochs} epochs"


def expert_d_measure(a, b):
    """Each run's mean D on the expert samples of the last epoch every run has samples of; None
    where a run has none."""
    epochs = reward_epochs(a + b)
    if not epochs:
        return None
    d = {r: np.mean(reward_samples(r)[epochs[-1]]["expert"]) for r in a + b}
    return [d[r] for r in a], [d[r] for r in b], f"mean D on expert samples, epoch {epochs[-1]}"


def d_steps_measure(a, b):
    """Each run's mean |D(t+1) - D(t)| along its evaluation episodes (how much D swings from one
    step to the next); None where a run has no eval_rewards."""
    episodes = {r: eval_episodes(r) for r in a + b}
    if any(e is None for e in episodes.values()):
        return None
    swing = {r: np.mean([np.mean(np.abs(np.diff(e.d))) for e in es]) for r, es in episodes.items()}
    return ([swing[r] for r in a], [swing[r] for r in b],
            "mean step-to-step change of D along the evaluation episodes")


def verdict(test, sign):
    """Whether a test of a difference expected to have `sign` (+1: above 0, -1: below) shows it:
    its confidence interval on the expected side of 0, on the other, or across it; for sign 0
    (no difference expected) whether one showed."""
    if test is None:
        return "too few runs"
    if math.isnan(test.p):
        return "untestable: the differences do not vary"
    if sign == 0:
        if test.low > 0 or test.high < 0:
            return "differs"
        return f"no difference shown ({POWER:.0%} power only for {test.detectable:.3f} or more)"
    if (test.low > 0 if sign > 0 else test.high < 0):
        return "holds"
    if (test.high < 0 if sign > 0 else test.low > 0):
        return "contradicted: the difference has the other sign"
    return f"not shown ({POWER:.0%} power only for a difference of {test.detectable:.3f} or more)"


def seed_pairs(runs_a, a, runs_b, b):
    """The values a (of runs_a) and b (of runs_b) of the seeds both sides have, in seed order."""
    seeds_a, seeds_b = by_seed(dict(zip(runs_a, a))), by_seed(dict(zip(runs_b, b)))
    common = sorted(set(seeds_a) & set(seeds_b))
    return [seeds_a[s] for s in common], [seeds_b[s] for s in common]


def demos_source(run):
    """Where a run's demos came from: 'train' when `cfgail train` recorded them itself (from the
    run seed's demo stream), else the dataset's folder name (`cfgail demos --seed S` records
    another stream than `train --seed S` does, so the two differ)."""
    return os.path.basename(os.path.normpath(read_config(run).get("demos") or "")) or "train"


def other_demos(runs_a, runs_b):
    """How many seeds both sides have whose two runs trained on different demos."""
    a, b = by_seed({r: r for r in runs_a}), by_seed({r: r for r in runs_b})
    return sum(demos_source(a[s]) != demos_source(b[s]) for s in set(a) & set(b))


class ClaimRow(str):
    """A table row's text, keeping its claim, its measure and the test its verdict reads (None
    when there is none), for the multiplicity count over all tables."""

    def __new__(cls, text, claim, measure, test):
        row = super().__new__(cls, text)
        row.claim, row.measure, row.test = claim, measure, test
        return row


def p_text(test):
    """A test's p for a table cell: '-' without a test, 'n/a' where it has no variance."""
    if test is None:
        return "-"
    return "n/a" if math.isnan(test.p) else f"{test.p:.3f}"


def row_text(claim, measure, first, second, tests, sign):
    """A table row (ClaimRow): first and second are (name, values); tests is (the test the
    verdict reads, what it is, the paired test or None, Welch's or None)."""
    test, kind, paired_test, welch_test = tests
    interval = "-" if test is None else \
        f"{test.diff:+.3f} [{test.low:+.3f}, {test.high:+.3f}] ({kind})"
    sides = [f"{name}: {mean_std_text(values, 3)} ({len(values)})"
             for name, values in (first, second)]
    return ClaimRow(f"| {claim} | {measure} | {sides[0]} | {sides[1]} | {interval} | "
                    f"{p_text(paired_test)} | {p_text(welch_test)} | "
                    f"{'-' if test is None else '%.3f' % test.detectable} | "
                    f"{verdict(test, sign)} |", claim, measure, test)


def claim_row(claim, sign, values, groups):
    """The row of a claim that group A is above (sign +1) or below (-1) group B: values is (A's
    values, B's values, measure), in the order of the runs of groups ([(label, runs)] of A and
    B); the verdict reads the paired test by seed where two seeds or more are on both sides (the
    pairs whose runs trained on different demos counted in its name), else Welch's."""
    (label_a, runs_a), (label_b, runs_b) = groups
    a, b, measure = values
    welch_test = welch(a, b)
    pairs = seed_pairs(runs_a, a, runs_b, b)
    paired_test = paired(*pairs)
    differ = other_demos(runs_a, runs_b)
    kind = f"paired, {len(pairs[0])} seeds" + (f", {differ} on other demos" if differ else "")
    tests = (paired_test, kind, paired_test, welch_test) if paired_test else \
        (welch_test, "Welch", None, welch_test)
    return row_text(claim, measure, (label_a, a), (label_b, b), tests, sign)


def comparison_rows(first, second, claims):
    """Rows of claims [(text, sign, measure)] about groups first and second ((label, runs)); a
    measure that has no data for them gives no row."""
    rows = []
    for text, sign, measure in claims:
        values = measure(first[1], second[1])
        if values is not None:
            rows.append(claim_row(text, sign, values, (first, second)))
    return rows


def claim_lines(task, by_demos):
    """Markdown lines: the task's table of the paper's claims (Fig. 4-7) and of the expert as
    counterfactual source against goalgail and cf_source=policy; empty where neither method ran."""
    base = {count: {l.method: runs for l, runs in labels.items() if not l.diffs}
            for count, labels in by_demos.items() if count > 0}
    rows = []
    ten = base.get(10, {})
    cf, gg = ("cf-goalgail", ten.get("cf-goalgail")), ("goalgail", ten.get("goalgail"))
    if cf[1] and gg[1]:
        rows += comparison_rows(cf, gg, [
            ("Fig. 4: cf-goalgail reaches a higher final success", 1, final_measure),
            ("Fig. 4: cf-goalgail learns faster", 1, auc_measure),
            ("Fig. 5: counterfactuals pull D on expert data down (paper: ~0.6 against goalgail's "
             "~0.9)", -1, expert_d_measure),
            ("Fig. 6: cf-goalgail's reward is steadier along an episode", -1, d_steps_measure)])
    # Fig. 7: ahead at every number of demos, and a milder decline towards few demos
    counts = sorted(c for c, methods in base.items() if {"goalgail", "cf-goalgail"} <= set(methods))
    if len(counts) > 1:
        for count in counts:
            rows += comparison_rows(("cf-goalgail", base[count]["cf-goalgail"]),
                                    ("goalgail", base[count]["goalgail"]),
                                    [(f"Fig. 7: cf-goalgail ahead at {count} demos", 1,
                                      final_measure)])
        rows.append(decline_claim(base, counts[0], counts[-1]))
    # the 10-demo runs trained on towards convergence
    longer = {l.method: (l, runs) for l, runs in longer_groups(by_demos, 10)}
    if {"goalgail", "cf-goalgail"} <= set(longer):
        rows += comparison_rows(longer["cf-goalgail"], longer["goalgail"], [
            (f"Fig. 7 at convergence: cf-goalgail ahead at 10 demos after "
             f"{longer['cf-goalgail'][0].diffs['epochs']} epochs", 1, final_measure)])
    # the expert demonstrations as counterfactual source (section 4.2's text), at every count
    for count in sorted(base):
        rows += expert_source_rows(by_demos.get(count, {}), base[count], count)
    # the same claims on each preset's base (cfgail train --preset)
    for count in sorted(by_demos):
        if count > 0:
            rows += preset_rows(by_demos[count], count)
    if not rows:
        return []
    return [f"### {task}: the paper's claims", "",
            f"Each row: a claim, the measure per run, both sides' mean +- sample std (runs), the "
            f"mean difference (first minus second) with its {1 - ALPHA:.0%} confidence interval "
            f"from Student's t (paired by seed where both sides have two seeds or more, else "
            f"Welch's; a seed's two runs share their evaluation goals, and their demos unless the "
            f"interval's note counts them 'on other demos': the demos `cfgail train` records "
            f"itself and those of `cfgail demos --seed` come from different streams), the paired "
            f"and Welch's two-sided p, the smallest true difference that test "
            f"detects with {POWER:.0%} power at level {ALPHA:g} (normal approximation of the "
            f"noncentral t: (t_{{{1 - ALPHA / 2:g}}} + t_{{{POWER:g}}}) x standard error; a little "
            f"optimistic at 3 seeds) and the verdict (holds: the interval lies on the claimed "
            f"side of 0).", "",
            f"| claim | measure | first | second | difference, {1 - ALPHA:.0%} CI | paired p | "
            "Welch p | detectable | verdict |",
            "|---|---|---|---|---|---|---|---|---|"] + rows + [""]


def expert_source_rows(labels, methods, count, preset=None):
    """Rows of cf_source=expert (section 4.2's text) against goalgail and cf_source=policy at
    `count` demos: final success and learning speed, and Fig. 5's claim against goalgail;
    labels are the count's groups, methods its base groups by method (of `preset`'s runs when
    given, a preset's JSON name)."""
    in_preset = {} if preset is None else {"preset": preset}
    expert = [(l, runs) for l, runs in labels.items()
              if l.method == "cf-goalgail" and l.diffs == {"cf_source": json.dumps("expert"),
                                                           **in_preset}]
    at = ("" if count == 10 else f" at {count} demos") + \
        ("" if preset is None else f" on {json.loads(preset)}")
    gg = ("goalgail", methods.get("goalgail"))
    rows = []
    for source in expert:
        for other in (gg, ("cf-goalgail cf_source=policy", methods.get("cf-goalgail"))):
            if other[1]:
                rows += comparison_rows(source, other, [
                    (f"cf_source=expert ahead of {other[0]}{at} in final success", 1,
                     final_measure),
                    (f"cf_source=expert ahead of {other[0]}{at} in learning speed", 1,
                     auc_measure)])
        # Fig. 5's claim with the counterfactuals made from expert tuples
        if gg[1]:
            rows += comparison_rows(source, gg, [
                (f"Fig. 5 with cf_source=expert{at}: counterfactuals pull D on expert data down",
                 -1, expert_d_measure)])
    return rows


def preset_rows(labels, count):
    """Rows of the claims on the base of each preset whose runs are among `labels` (a count's
    groups): Fig. 4's and Fig. 5's claims, the expert as counterfactual source, and the preset's
    goalgail against the usual goalgail."""
    rows = []
    at = "" if count == 10 else f" at {count} demos"
    for preset in sorted({l.diffs["preset"] for l in labels if set(l.diffs) == {"preset"}}):
        name = json.loads(preset)
        methods = {l.method: runs for l, runs in labels.items() if l.diffs == {"preset": preset}}
        cf, gg = methods.get("cf-goalgail"), methods.get("goalgail")
        if cf and gg:
            rows += comparison_rows(("cf-goalgail", cf), ("goalgail", gg), [
                (f"Fig. 4 on {name}{at}: cf-goalgail reaches a higher final success", 1,
                 final_measure),
                (f"Fig. 4 on {name}{at}: cf-goalgail learns faster", 1, auc_measure),
                (f"Fig. 5 on {name}{at}: counterfactuals pull D on expert data down", -1,
                 expert_d_measure)])
        rows += expert_source_rows(labels, methods, count, preset)
        usual = group_of(labels, "goalgail", {})
        if gg and usual:
            rows += comparison_rows((f"goalgail on {name}", gg), ("goalgail", usual), [
                (f"goalgail on {name}{at} ahead of goalgail on cfgail's base", 1,
                 final_measure)])
    return rows


def decline_claim(base, low, high):
    """The row of Fig. 7's milder decline: the per-seed differences cf-goalgail - goalgail at
    `low` demos against those at `high` (Welch's test between the two sets, which come from
    different runs; a milder decline for cf-goalgail makes the first set larger)."""
    gaps = []
    for count in (low, high):
        cf, gg = base[count]["cf-goalgail"], base[count]["goalgail"]
        a, b, measure = final_measure(cf, gg)
        ahead, behind = seed_pairs(cf, a, gg, b)
        gaps.append([x - y for x, y in zip(ahead, behind)])
    test = welch(*gaps)
    return row_text(f"Fig. 7: cf-goalgail declines less from {high} to {low} demos",
                    f"{measure}, cf-goalgail minus goalgail per seed",
                    (f"{low} demos", gaps[0]), (f"{high} demos", gaps[1]),
                    (test, "Welch", None, test), 1)


def multiplicity_lines(lines):
    """Markdown lines: how many tests of success (final success and learning speed) the claims
    tables in `lines` hold, and which of them survive Holm's correction at ALPHA (the smallest p
    against ALPHA / m, the next against ALPHA / (m - 1), ..., stopping at the first that fails);
    empty when they hold none."""
    rows = [r for r in lines if isinstance(r, ClaimRow) and r.test is not None
            and "success" in r.measure]
    tests = [r for r in rows if not math.isnan(r.test.p)]
    untestable = len(rows) - len(tests)
    if not tests:
        return []
    ranked = sorted(tests, key=lambda r: r.test.p)
    survivors = []
    for i, row in enumerate(ranked):
        if row.test.p > ALPHA / (len(ranked) - i):
            break
        survivors.append(row)
    named = "; ".join(f"{r.claim} (p {r.test.p:.3g})" for r in survivors) or "none"
    return ["## Multiplicity", "",
            f"The claims tables above hold {len(tests)} tests of success (final success and "
            f"learning speed, each by the test its verdict reads). At level {ALPHA:g} with Holm's "
            f"correction over all {len(tests)}, these survive: {named}. The smallest p is "
            f"{ranked[0].test.p:.3g} ({ranked[0].claim})." +
            (f" {untestable} more {'row has' if untestable == 1 else 'rows have'} differences "
             "that do not vary, so no test, and not counted." if untestable else ""), ""]
