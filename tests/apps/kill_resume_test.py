"""One writer per run: a resume of a run that another process trains is refused, naming that
process's PID, and the run is free again once that process is killed.

kill -9 of `cfgail train` at random instants (while it records demos, writes its first
checkpoint, trains, or promotes a checkpoint), each followed by a new call: `train --resume` where
the folder holds a run, else the same `train --run` again (over cfgail's own unfinished start).
The run must end with the same non-timing progress.csv rows as an uninterrupted run, and with no
staging folder left.

usage: kill_resume_test.py CFGAIL_BINARY
"""
import csv
import os
import random
import subprocess
import sys
import tempfile
import time

TINY = ["--env", "FetchReach", "--method", "cf-goalgail", "--epochs", "4", "--seed", "5",
        "--set", "cycles=2", "--set", "updates_per_cycle=3", "--set", "batch_size=32",
        "--set", "test_episodes=2", "--set", "num_demos=2", "--set", "reward_samples=16",
        "--set", "discriminator.updates_per_cycle=2", "--set", "discriminator.batch_size=32",
        "--set", "scm.pretrain_iterations=20", "--set", "scm.batch_size=32", "--quiet"]
KILLS = 8


def progress(run):
    """progress.csv's rows without the wall-time columns."""
    with open(os.path.join(run, "progress.csv"), newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, c in enumerate(rows[0]) if c not in ("wall_s", "time/updates_per_s")]
    return [[row[i] for i in keep] for row in rows]


def call(binary, run):
    """The call that continues `run`: a resume where it holds a run, else a start."""
    if os.path.exists(os.path.join(run, "config.json")):
        return [binary, "train", "--resume", run, "--quiet"]
    return [binary, "train", "--run", run] + TINY


def check_one_writer(binary, root):
    """A resume of a run while another process trains it is refused, naming that process."""
    run = os.path.join(root, "locked")
    longer = [arg if arg != "4" else "40" for arg in TINY]  # --epochs 40: seconds of training
    first = subprocess.Popen([binary, "train", "--run", run] + longer, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    while first.poll() is None and not os.path.exists(os.path.join(run, "config.json")):
        time.sleep(0.01)
    second = subprocess.run([binary, "train", "--resume", run], capture_output=True, text=True)
    holder_alive = first.poll() is None
    first.kill()
    first.wait()
    expected = f"in use by another process (pid {first.pid})"
    if not holder_alive or second.returncode != 1 or expected not in second.stderr:
        sys.exit(f"a second writer was not refused (holder alive: {holder_alive}): "
                 f"exit {second.returncode}, {second.stderr}")
    # the holder's death frees the run
    again = subprocess.run([binary, "eval", run, "--episodes", "1"], capture_output=True, text=True)
    if again.returncode != 0:
        sys.exit(f"the run stayed locked after its writer died: {again.stderr}")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    binary = os.path.abspath(sys.argv[1])
    rng = random.Random(int(os.environ.get("CFGAIL_KILL_SEED", "1")))
    with tempfile.TemporaryDirectory(prefix="cfgail_kill_resume_") as root:
        straight, killed = os.path.join(root, "straight"), os.path.join(root, "killed")
        start = time.monotonic()
        subprocess.run([binary, "train", "--run", straight] + TINY, check=True,
                       capture_output=True)
        seconds = time.monotonic() - start
        check_one_writer(binary, root)
        # runs killed at instants spread over a whole run's length, each continued until it
        # ends, until KILLS kills in all
        kills, runs = 0, 0
        while kills < KILLS:
            runs += 1
            killed = os.path.join(root, f"killed{runs}")
            while True:
                process = subprocess.Popen(call(binary, killed), stdout=subprocess.DEVNULL,
                                           stderr=subprocess.PIPE)
                try:
                    process.wait(timeout=rng.uniform(0.05, 1.2 * seconds))
                except subprocess.TimeoutExpired:
                    process.kill()
                    process.wait()
                    kills += 1
                    continue
                if process.returncode != 0:
                    sys.exit(f"a call after a kill failed: {process.stderr.read().decode()}")
                break
            ours, theirs = progress(killed), progress(straight)
            if ours != theirs:
                differing = [f"{a} != {b}" for a, b in zip(ours, theirs) if a != b]
                sys.exit(f"{killed} (after {kills} kills in all): progress.csv differs from the "
                         f"uninterrupted run's: {len(ours)} rows against {len(theirs)}, "
                         f"{differing[:2]}")
            staging = [name for name in os.listdir(killed) if ".tmp" in name]
            if staging:
                sys.exit(f"{killed}: staging left behind: {staging}")
        print(f"kill_resume_test: {kills} kills over {runs} runs (an uninterrupted one takes "
              f"{seconds:.1f} s), each run then with the same {len(progress(straight)) - 1} "
              "progress rows as the uninterrupted run")


if __name__ == "__main__":
    main()
