"""Run directories: finding them, reading their files, and grouping them by task, number of
demos and a label made of the method and the config keys their runs differ in."""
import collections
import csv
import functools
import gzip
import json
import os

from plot_curves import read_progress
from summarise import eval_success

# the methods that learn from demos, and the order of methods in tables and legends
IMITATION = ["goalgail", "cf-goalgail"]
METHOD_ORDER = ["goalgail", "cf-goalgail", "her"]


def find_runs(root, skip):
    """Run directories under root (sorted), leaving out the folder `skip`."""
    runs = []
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if os.path.join(folder, d) != skip)
        if "config.json" in files and "progress.csv" in files:
            runs.append(folder)
    return runs


@functools.lru_cache(maxsize=None)
def read_config(run):
    """The run's config.json without its format_version (the file's, not a config key); read once
    per run."""
    with open(os.path.join(run, "config.json")) as f:
        config = json.load(f)
    config.pop("format_version", None)
    return config


# config keys that cfgail gained after runs were committed, with the value the older runs,
# which lack them, ran with
ADDED_KEYS = {"ranks": "1", "ddpg.bf16_matmul": "false", "discriminator.bf16_matmul": "false",
              "scm.bf16_matmul": "false", "success_reward": "0.0", "d_reward_weight": "1.0",
              "target_clip": '"reward-range"', "cycle_order": '"d-then-policy"', "preset": '""',
              "discriminator.activation": '"relu"', "discriminator.reward_eps": "0.0",
              "discriminator.policy_goals": '"relabelled"', "discriminator.action_noise": "0.0",
              "allow_emulated_bf16": "false"}


def flat_config(config, prefix=""):
    """A nested config as {dotted key: value in JSON} ('ddpg.bf16_matmul': 'false'); scm.cf_*,
    where newer runs keep the counterfactual keys, reads as the top-level cf_* of older ones, and
    a key of ADDED_KEYS that a run lacks holds the value it ran with."""
    flat = dict(ADDED_KEYS) if not prefix else {}
    for key, value in config.items():
        dotted = prefix + key
        if isinstance(value, dict):
            flat.update(flat_config(value, dotted + "."))
        else:
            flat[dotted[len("scm."):] if dotted.startswith("scm.cf_") else dotted] = \
                json.dumps(value)
    return flat


def seed_order(runs):
    """The runs sorted by their config's seed (then name), so 'the first run' is the lowest seed."""
    return sorted(runs, key=lambda run: (read_config(run).get("seed", 0), run))


class Label(str):
    """A group's name, the method and the config keys in which its runs differ from the method's
    usual runs ('cf-goalgail cf_sigma=0.1'); keeps both as .method and .diffs ({key: JSON})."""

    def __new__(cls, method, diffs):
        text = " ".join([method] + [f"{k}={v.strip(chr(34))}" for k, v in sorted(diffs.items())])
        label = super().__new__(cls, text)
        label.method, label.diffs = method, diffs
        return label


# the config keys `--set bf16=true` sets: a group differing in exactly these is the bf16 twin of
# its method's usual runs
BF16 = {"ddpg.bf16_matmul": json.dumps(True), "discriminator.bf16_matmul": json.dumps(True),
        "scm.bf16_matmul": json.dumps(True)}


# config keys that place a run rather than make it a variant: the groups' other dimensions
# (task, method, number of demos), its seed and its demos folder
PLACE_KEYS = {"env", "method", "num_demos", "seed", "demos"}


def most(values, count):
    """The values with the highest count(value)."""
    top = max(map(count, values))
    return [v for v in values if count(v) == top]


def family(config):
    """A flat config's method and preset (JSON values): the runs whose usual values a run's are
    compared with, so that a preset's runs are labelled by the preset, not by each of its keys."""
    return config["method"], config["preset"]


def usual_values(configs):
    """{family: {key: JSON value}} of flat configs: per key, the value most of the family's runs
    that have the key hold; a tie goes to the tied value most runs of all families hold, and a
    key still tied has no usual value (it labels no run)."""
    everywhere = collections.Counter((k, v) for c in configs for k, v in c.items())
    usual = {}
    for method in {family(c) for c in configs}:
        counts = collections.Counter((k, v) for c in configs if family(c) == method
                                     for k, v in c.items() if k not in PLACE_KEYS)
        values = collections.defaultdict(list)
        for key, value in counts:
            values[key].append(value)
        usual[method] = {}
        for key, held in values.items():
            # the values most of the method's runs hold; of those, the ones most runs hold
            held = most(held, lambda v: counts[key, v])
            held = most(held, lambda v: everywhere[key, v])
            if len(held) == 1:
                usual[method][key] = held[0]
    return usual


def group_runs(runs):
    """{task: {num_demos: {Label: [run, ...]}}} from each run's config.json, labelled by its
    preset, if any, and the keys in which it differs from the usual values of its method's runs
    of that preset (usual_values)."""
    configs = {run: flat_config(read_config(run)) for run in runs}
    usual = usual_values(list(configs.values()))
    groups = collections.defaultdict(lambda: collections.defaultdict(dict))
    for run, config in configs.items():
        method = json.loads(config["method"])
        reference = usual[family(config)]
        diffs = {k: v for k, v in config.items() if k in reference and v != reference[k]}
        if json.loads(config["preset"]):
            diffs["preset"] = config["preset"]
        label = Label(method, diffs)
        demos = 0 if method == "her" else read_config(run)["num_demos"]
        groups[read_config(run)["env"]][demos].setdefault(label, []).append(run)
    return groups


def group_of(labels, method, diffs):
    """The runs of `method`'s group in labels ({Label: runs}) that differs from its usual runs
    in exactly `diffs` ({}: the usual runs themselves), or None."""
    return next((runs for l, runs in labels.items() if l.method == method and l.diffs == diffs),
                None)


def ordered(labels):
    """Labels with the base methods first (goalgail first: p-values are against it)."""
    def key(label):
        return (METHOD_ORDER.index(label.method) if label.method in METHOD_ORDER else 99, label)
    return sorted(labels, key=key)


def curve_groups(by_demos, count):
    """[(label, runs)] of the base methods at `count` demos, her (no demos) added."""
    base = [(l, r) for l, r in by_demos.get(count, {}).items() if not l.diffs]
    base += [(l, r) for l, r in by_demos.get(0, {}).items()]
    return [(l, dict(base)[l]) for l in ordered(dict(base))]


def longer_groups(by_demos, count):
    """[(label, runs)] at `count` demos of the imitation methods' groups that differ from their
    method's usual runs in the number of epochs alone (runs trained on towards convergence)."""
    labels = by_demos.get(count, {})
    return [(l, labels[l]) for l in ordered(labels)
            if l.method in IMITATION and set(l.diffs) == {"epochs"}]


def final_success(runs):
    """({run: success at the end of training}, what it is): the evaluations of the last
    checkpoints (eval.json) when every run has one, else the last epoch's test episodes."""
    last = {r: read_progress(r)[-1] for r in runs}
    evaluated = {r: eval_success(r, int(last[r]["epoch"])) for r in runs}
    if all(evaluated.values()):
        episodes = "/".join(map(str, sorted({e[1] for e in evaluated.values()})))
        return {r: e[0] for r, e in evaluated.items()}, f"evaluated success ({episodes} episodes)"
    return {r: last[r]["test/success_rate"] for r in runs}, "final test success"


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@functools.lru_cache(maxsize=None)
def evaluation_csv(run, stem):
    """The rows of the run's <stem>.csv written by `cfgail eval --rewards` (results/ keeps it
    gzipped as <stem>.csv.gz), or None when it has neither; read once per run."""
    for name, opener in ((stem + ".csv.gz", gzip.open), (stem + ".csv", open)):
        path = os.path.join(run, name)
        if os.path.exists(path):
            with opener(path, "rt", newline="") as f:
                return list(csv.DictReader(f))
    return None
