"""Run directories: finding them, reading their files, and grouping them by task, number of
demos and a label made of the method and the config keys their runs differ in."""
import collections
import csv
import functools
import gzip
import json
import os

# config keys that make a run a variant, with their defaults (train/config.h) and the methods
# they apply to; a run differing in one is labelled by it, e.g. 'cf-goalgail sigma=0.1'
IMITATION = ["goalgail", "cf-goalgail"]
VARIANT_KEYS = {
    "cf_sigma": ("sigma", 0.05, ["cf-goalgail"]),
    "cf_source": ("source", "policy", ["cf-goalgail"]),
    "policy_input": ("policy_input", "state-goal-motivator", ["cf-goalgail"]),
    "reward": ("reward", "log-d", IMITATION),
    "episodes_per_cycle": ("episodes_per_cycle", 2, IMITATION + ["her"]),
    "updates_per_cycle": ("updates_per_cycle", 40, IMITATION + ["her"]),
    "batch_size": ("batch_size", 256, IMITATION + ["her"]),
    "ddpg.bf16_matmul": ("bf16", False, IMITATION + ["her"]),
    "discriminator.relabel_p": ("d_relabel", 0.8, IMITATION),
    "discriminator.mismatch_p": ("d_mismatch", 0.0, IMITATION),
}
METHOD_ORDER = ["goalgail", "cf-goalgail", "her"]


def find_runs(root, skip):
    """Run directories under root (sorted), leaving out the folder `skip`."""
    runs = []
    for folder, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if os.path.join(folder, d) != skip)
        if "config.json" in files and "progress.csv" in files:
            runs.append(folder)
    return runs


def config_value(config, dotted):
    """The value of a dotted key ('ddpg.bf16_matmul') in a nested config, None when absent."""
    for part in dotted.split("."):
        if not isinstance(config, dict) or part not in config:
            return None
        config = config[part]
    return config


def seed_order(runs):
    """The runs sorted by their config's seed (then name), so 'the first run' is the lowest seed."""
    def key(run):
        with open(os.path.join(run, "config.json")) as f:
            return (json.load(f).get("seed", 0), run)
    return sorted(runs, key=key)


def run_label(config):
    """The method plus the variant keys that differ from their defaults."""
    parts = [config["method"]]
    for key, (name, default, methods) in VARIANT_KEYS.items():
        value = config_value(config, key)
        if config["method"] in methods and value is not None and value != default:
            parts.append(f"{name}={json.dumps(value).strip(chr(34))}")
    return " ".join(parts)


def group_runs(runs):
    """{task: {num_demos: {label: [run, ...]}}} from each run's config.json."""
    groups = collections.defaultdict(lambda: collections.defaultdict(dict))
    for run in runs:
        with open(os.path.join(run, "config.json")) as f:
            config = json.load(f)
        demos = 0 if config["method"] == "her" else config["num_demos"]
        groups[config["env"]][demos].setdefault(run_label(config), []).append(run)
    return groups


def label_method(label):
    """The method a group label starts with ("cf-goalgail sigma=0.1" -> "cf-goalgail")."""
    return label.split(" ")[0]


def ordered(labels):
    """Labels with the base methods first (goalgail first: p-values are against it)."""
    def key(label):
        method = label_method(label)
        return (METHOD_ORDER.index(method) if method in METHOD_ORDER else 99, label)
    return sorted(labels, key=key)


def curve_groups(by_demos, count):
    """[(label, runs)] of the base methods at `count` demos, her (no demos) added."""
    base = [(l, r) for l, r in by_demos.get(count, {}).items() if " " not in l]
    base += [(l, r) for l, r in by_demos.get(0, {}).items()]
    return [(l, dict(base)[l]) for l in ordered(dict(base))]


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
