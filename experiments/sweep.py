#!/usr/bin/python3
"""Runs every training run of a figure config, `jobs` processes at a time, resumably.

    sweep.py experiments/fig4.json [more configs...] [--jobs 2] [--cfgail build/apps/cfgail/cfgail]
             [--ranks R] [--results results] [--max-runs N] [--dry-run | --status]

A config lists "tasks", "methods", "num_demos" (counts), "seeds", "epochs", an optional "set"
({key: value} passed as --set key=value to every run), optional "variants" ({name: {key: value}}:
each run is repeated once per variant with its keys set, in <run dir>-<name>; the name "" keeps the
plain run dir; a variant's "methods": [...] limits it to those methods, and its "preset": NAME is
passed as --preset NAME, under the config's "set" and the variant's other keys) and "root" (where
run dirs go). Each
(task, count, seed) gets its demos recorded once under <root>/demos/ and shared by all methods,
so both methods see the same demonstrations. A finished run is skipped, an interrupted one is
resumed from its checkpoint, so the sweep can be stopped and started again at any time. A run
collected into results/<method>/<name> (experiments/collect_results.sh) with all its epochs
counts as finished too, so a fresh clone, which has no runs/, goes on where the committed results
stop; unless its run.json names a "-dirty" commit (trained from an uncommitted tree): such a run
is trained again. Configs may share a root (Fig. 7's 10-demo runs are Fig. 4's); one sweep runs in a root at
a time.
Every run trains with one OPENBLAS_CORETYPE (--blas-core: the environment's, else Haswell), so
that the runs of a comparison, and a run resumed on another machine, compute alike.
With --ranks R > 1 each run trains on R MPI ranks (`mpirun -np R cfgail train`, R x the episodes
and batches per cycle, as baselines HER's workers) in <run dir>-ranks<R>: a machine of many cores
runs fewer, faster runs (jobs x R processes in all).
Several configs make one queue, in the order given (a run dir two configs name runs once, as the
first names it), so a core that the first config's last runs leave free starts the next's.
"""
import argparse
import csv
import fcntl
import itertools
import json
import os
import shlex
import shutil
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

_say_lock = threading.Lock()


def say(text):
    """Prints one whole line (the pool's threads would interleave print's pieces)."""
    with _say_lock:
        sys.stdout.write(text + "\n")
        sys.stdout.flush()


def epochs_done(run_dir):
    """Finished epochs of a run (rows of progress.csv), 0 when there are none."""
    try:
        with open(os.path.join(run_dir, "progress.csv"), newline="") as f:
            return sum(1 for _ in csv.DictReader(f))
    except OSError:
        return 0


def collected_dir(args, method, run_dir):
    """Where experiments/collect_results.sh puts a run dir's results: <results>/<method>/<name>,
    <name> being the run dir's name without its method (the script's ${name/-$method-/-})."""
    name = os.path.basename(run_dir).replace(f"-{method}-", "-", 1)
    return os.path.join(args.results, method, name)


def trained_clean(run_dir):
    """Whether run.json says the run trained from a committed tree: a commit ending in "-dirty"
    (or no run.json) means its binary cannot be named, so the sweep trains it again."""
    try:
        with open(os.path.join(run_dir, "run.json")) as f:
            commit = json.load(f).get("commit", "")
    except (OSError, ValueError):
        return False
    return bool(commit) and not commit.endswith("-dirty")


def as_flags(keys):
    """{key: value} as cfgail's --set flags, values in JSON."""
    return [f"--set={k}={json.dumps(v)}" for k, v in keys.items()]


def run(command, log_path, dry_run):
    """Runs one command with its output in log_path; returns its exit code."""
    say(" ".join(command))
    if dry_run:
        return 0
    with open(log_path, "a") as log:
        return subprocess.call(command, stdout=log, stderr=subprocess.STDOUT)


def load_config(path):
    """A figure config, checked: its keys, and "variants" ({name: {key: value}}, default
    {"": {}})."""
    try:
        with open(path) as f:
            cfg = json.load(f)
        missing = [k for k in ("tasks", "methods", "num_demos", "seeds", "epochs", "root")
                   if k not in cfg]
        if missing:
            sys.exit(f"sweep: {path}: missing keys {', '.join(missing)}")
        cfg["epochs"] = int(cfg["epochs"])
    except (OSError, ValueError, TypeError) as e:
        sys.exit(f"sweep: {path}: {e}")
    cfg.setdefault("variants", {"": {}})
    variants = cfg["variants"]
    if not isinstance(variants, dict) or not variants or \
            not all(isinstance(v, dict) for v in variants.values()):
        sys.exit(f"sweep: {path}: \"variants\" must be a non-empty object of "
                 "{name: {key: value}}")
    return cfg


def record_demos(cfg, args):
    """Demos once per (task, count, seed) of a config, under <root>/demos/, shared by every
    method."""
    root = cfg["root"]
    for task, count, seed in itertools.product(cfg["tasks"], cfg["num_demos"], cfg["seeds"]):
        demos = os.path.join(root, "demos", f"{task}-{count}-s{seed}")
        if not os.path.exists(os.path.join(demos, "data", "main_data.hdf5")):
            os.makedirs(os.path.dirname(demos), exist_ok=True)
            cmd = [args.cfgail, "demos", "--env", task, "--episodes", str(count), "--seed",
                   str(seed), "--out", demos]
            if run(cmd, demos + ".log", args.dry_run) != 0:
                sys.exit(f"sweep: recording {demos} failed (see {demos}.log)")


def training_jobs(cfg, args, queued):
    """A config's unfinished runs as (command, run dir, epochs), seed by seed (so each seed's
    methods finish together and can be committed as a comparable pair): a run already in `queued`
    (the run dirs of earlier configs) or finished is skipped, a started one resumed, else
    started."""
    root, epochs = cfg["root"], cfg["epochs"]
    overrides = as_flags(cfg.get("set", {}))
    jobs = []
    for seed, task, count, method, variant in itertools.product(
            cfg["seeds"], cfg["tasks"], cfg["num_demos"], cfg["methods"], cfg["variants"]):
        keys = dict(cfg["variants"][variant])
        if method not in keys.pop("methods", [method]):
            continue
        # a preset goes first, under every --set (cfgail applies --preset before them)
        preset = [f"--preset={keys.pop('preset')}"] if "preset" in keys else []
        suffix = (f"-{variant}" if variant else "") + (f"-ranks{args.ranks}" if args.ranks > 1 else "")
        run_dir = os.path.join(root, f"{task}-{method}-{count}demos-s{seed}{suffix}")
        if run_dir in queued:
            continue
        queued.add(run_dir)
        if epochs_done(run_dir) >= epochs:
            say(f"done     {run_dir}")
            continue
        collected = collected_dir(args, method, run_dir)
        if epochs_done(collected) >= epochs:
            if trained_clean(collected):
                say(f"done     {run_dir} (collected in {collected})")
                continue
            say(f"retrain  {run_dir} ({collected} trained from an uncommitted tree)")
        launch = shlex.split(args.mpirun) + ["-np", str(args.ranks)] if args.ranks > 1 else []
        if os.path.exists(os.path.join(run_dir, "config.json")):
            cmd = launch + [args.cfgail, "train", "--resume", run_dir]
        else:
            demos = os.path.join(root, "demos", f"{task}-{count}-s{seed}")
            cmd = launch + [args.cfgail, "train", "--env", task, "--method", method, "--seed", str(seed),
                   "--epochs", str(epochs), "--demos", demos, "--run", run_dir] + preset + overrides \
                + as_flags(keys)
        jobs.append((cmd, run_dir, epochs))
    return jobs


def queue(configs, args):
    """The unfinished runs of all configs, in order, each run dir once; and how many runs the
    configs name."""
    queued, jobs = set(), []
    for cfg in configs:
        jobs += training_jobs(cfg, args, queued)
    return jobs, len(queued)


def print_status(configs, args):
    """Each unfinished run of the queue as '<done>/<epochs> epochs <run dir>' (the finished ones
    as 'done'), then the runs and epochs done of all."""
    jobs, runs = queue(configs, args)
    left = 0
    for _, run_dir, epochs in jobs:
        done = epochs_done(run_dir)
        say(f"{done:>4}/{epochs} epochs {run_dir}")
        left += epochs - done
    say(f"{runs - len(jobs)} of {runs} runs done, {left} epochs to go")


def lock_root(root):
    """Holds <root>/.sweep.lock for the sweep's life: two sweeps would train the same run dirs at
    once."""
    os.makedirs(root, exist_ok=True)
    lock = open(os.path.join(root, ".sweep.lock"), "w")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        sys.exit(f"sweep: another sweep is running in {root} (it holds {lock.name})")
    return lock


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("configs", nargs="+", metavar="config",
                        help="figure config JSON; several make one queue, in order")
    parser.add_argument("--jobs", type=int, default=2, help="training processes at once")
    parser.add_argument("--blas-core", default=os.environ.get("OPENBLAS_CORETYPE", "Haswell"),
                        help="OPENBLAS_CORETYPE of every run (default: the environment's, else "
                             "Haswell, whose kernels every x86-64 CPU with AVX2 runs, so that a "
                             "run resumed on another machine continues the same computation)")
    parser.add_argument("--cfgail", default="build/apps/cfgail/cfgail", help="the cfgail binary")
    parser.add_argument("--ranks", type=int, default=1,
                        help="MPI ranks per run (> 1: mpirun -np RANKS, run dirs end in -ranksRANKS)")
    parser.add_argument("--mpirun", default="mpirun",
                        help="the MPI launcher with its options, e.g. 'mpirun --hostfile hosts' "
                             "(as root OpenMPI also wants --allow-run-as-root)")
    parser.add_argument("--results", default="results",
                        help="collected results; a run with all its epochs there counts as finished")
    parser.add_argument("--max-runs", type=int, metavar="N",
                        help="train only the first N unfinished runs of the queue, then stop (so "
                             "that a session of known length ends with no run cut short)")
    parser.add_argument("--dry-run", action="store_true", help="print the commands only")
    parser.add_argument("--status", action="store_true",
                        help="print each run's finished epochs and the totals; start nothing")
    args = parser.parse_args()
    configs = [load_config(path) for path in args.configs]
    if args.jobs < 1:
        sys.exit("sweep: --jobs must be positive")
    if args.ranks < 1:
        sys.exit("sweep: --ranks must be positive")
    if args.max_runs is not None and args.max_runs < 1:
        sys.exit("sweep: --max-runs must be positive")
    if args.status:
        print_status(configs, args)
        return
    if not args.dry_run and shutil.which(args.cfgail) is None:
        sys.exit(f"sweep: --cfgail {args.cfgail}: not an executable file (build it, or name the "
                 "cfgail binary)")
    # one kernel set for every run of the sweep, passed to them through the environment
    os.environ["OPENBLAS_CORETYPE"] = args.blas_core
    say(f"sweep: OPENBLAS_CORETYPE={args.blas_core} for every run")
    # held (not read) until the sweep ends
    locks = [] if args.dry_run else \
        [lock_root(root) for root in dict.fromkeys(cfg["root"] for cfg in configs)]

    # every config's demos first, then one queue of their runs
    for cfg in configs:
        record_demos(cfg, args)
    jobs, _ = queue(configs, args)
    jobs = jobs[:args.max_runs]
    # each run's end as "[k/n] finished <run dir> after <minutes> min", with the time the rest
    # would take at the mean minutes per epoch of the epochs trained so far (a resumed run trains
    # only its missing epochs)
    minutes, trained, ended = [], [], set()

    def train(job):
        start, before = time.monotonic(), epochs_done(job[1])
        code = run(job[0], job[1] + ".log", args.dry_run)
        if not args.dry_run:
            status = "finished" if code == 0 else f"failed (exit {code})"
            with _say_lock:
                minutes.append((time.monotonic() - start) / 60)
                trained.append(max(epochs_done(job[1]) - before, 1))
                ended.add(job[1])
                rest = [max(e - epochs_done(d), 0) for _, d, e in jobs if d not in ended]
                eta = sum(minutes) / sum(trained) * sum(rest) / min(args.jobs, max(len(rest), 1)) / 60
            say(f"[{len(minutes)}/{len(jobs)}] {status} {job[1]} after "
                f"{minutes[-1]:.0f} min; {len(rest)} to go, about {eta:.1f} h")
        return code

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        codes = list(pool.map(train, jobs))
    failed = [j[1] + ".log" for j, c in zip(jobs, codes) if c != 0]
    if failed:
        sys.exit("sweep: failed runs, see " + ", ".join(failed))


if __name__ == "__main__":
    main()
