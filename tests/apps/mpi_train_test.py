"""`mpirun -np N cfgail train`, end to end:
- mpirun -np 1 trains exactly what a plain process trains (non-timing progress.csv columns);
- 2 ranks: a run stopped after 1 epoch and resumed, then killed (kill -9 of rank 1 during an
  epoch) and resumed again, ends with the rows of an uninterrupted 2-rank run; the checkpoint
  holds both ranks' parts; resuming it with 1 process is a clear error naming both numbers;
- 2 ranks: a rank stopped with SIGSTOP ends the job within --mpi-timeout with one clear line,
  and the run resumes;
- 2 ranks: FetchReach her reaches >= 0.9 success (50 evaluation episodes) within the budget of the
  one-process Reach learning test (3 epochs of 10 cycles); eval and render open the run in one
  process.

usage: mpi_train_test.py MPIRUN CFGAIL_BINARY
"""
import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

TINY = ["--env", "FetchReach", "--method", "cf-goalgail", "--seed", "5",
        "--set", "cycles=3", "--set", "updates_per_cycle=3", "--set", "batch_size=32",
        "--set", "test_episodes=3", "--set", "num_demos=2", "--set", "reward_samples=16",
        "--set", "discriminator.updates_per_cycle=2", "--set", "discriminator.batch_size=32",
        "--set", "scm.pretrain_iterations=20", "--set", "scm.batch_size=32", "--quiet"]


def progress(run):
    """progress.csv's rows without the wall-time columns."""
    with open(os.path.join(run, "progress.csv"), newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, c in enumerate(rows[0]) if c not in ("wall_s", "time/updates_per_s")]
    return [[row[i] for i in keep] for row in rows]


def rank_process(mpirun_pid, rank):
    """The PID of rank `rank` among mpirun's children (from its OMPI_COMM_WORLD_RANK), or None."""
    children = subprocess.run(["pgrep", "-P", str(mpirun_pid)], capture_output=True, text=True)
    for pid in map(int, children.stdout.split()):
        try:
            with open(f"/proc/{pid}/environ", "rb") as f:
                environ = f.read().split(b"\0")
        except OSError:
            continue
        if f"OMPI_COMM_WORLD_RANK={rank}".encode() in environ:
            return pid
    return None


def run(cmd, expect_ok=True):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if expect_ok and r.returncode != 0:
        sys.exit(f"failed ({r.returncode}): {' '.join(cmd)}\n{r.stdout}\n{r.stderr}")
    return r


def main():
    mpirun, binary = sys.argv[1], sys.argv[2]
    mpi = lambda n: [mpirun, "-np", str(n), "--oversubscribe", binary]
    root = tempfile.mkdtemp(prefix="cfgail_mpi_")

    # mpirun -np 1 is one plain process
    plain, single = os.path.join(root, "plain"), os.path.join(root, "np1")
    run([binary, "train", "--run", plain, "--epochs", "2"] + TINY)
    run(mpi(1) + ["train", "--run", single, "--epochs", "2"] + TINY)
    if progress(plain) != progress(single):
        sys.exit("mpirun -np 1 trained differently from a plain process")

    # 2 ranks, uninterrupted
    whole = os.path.join(root, "whole")
    run(mpi(2) + ["train", "--run", whole, "--epochs", "4"] + TINY)
    if json.load(open(os.path.join(whole, "config.json")))["ranks"] != 2:
        sys.exit("config.json does not say 2 ranks")
    state = json.load(open(os.path.join(whole, "checkpoint", "state.json")))
    if state.get("ranks") != 2 or "rank-1/buffer.bin" not in state["files"]:
        sys.exit("the checkpoint does not hold rank 1's part")
    rows = progress(whole)
    steps = [int(r[1]) for r in rows[1:]]
    if steps != [2 * 3 * 2 * 50 * e for e in range(1, 5)]:
        sys.exit(f"env_steps {steps} are not both ranks' (2 ranks x 3 cycles x 2 episodes x 50)")

    # 2 ranks: stop after 1 epoch, resume; kill -9 rank 1 during epoch 3, resume
    parted = os.path.join(root, "parted")
    run(mpi(2) + ["train", "--run", parted, "--epochs", "4", "--stop-after", "1"] + TINY)
    refused = run([binary, "train", "--resume", parted], expect_ok=False)
    if refused.returncode != 1 or "trains on 2 ranks" not in refused.stderr \
            or "this resume has 1" not in refused.stderr:
        sys.exit(f"a 1-process resume of a 2-rank run was not a clear error: {refused.stderr}")
    job = subprocess.Popen(mpi(2) + ["train", "--resume", parted, "--quiet"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # wait for epoch 2's row, then kill rank 1 (a child of mpirun) while epoch 3 trains
    while job.poll() is None and len(progress(parted)) < 3:
        time.sleep(0.05)
    children = subprocess.run(["pgrep", "-P", str(job.pid)], capture_output=True, text=True)
    ranks = [int(p) for p in children.stdout.split()]
    killed = job.poll() is None and len(ranks) == 2
    if killed:
        os.kill(max(ranks), 9)
    job.wait()
    if killed and job.returncode == 0:
        sys.exit("mpirun reported success after a rank was killed")
    run(mpi(2) + ["train", "--resume", parted] + ["--quiet"])
    if progress(parted) != rows:
        sys.exit("stop, resume, kill -9 and resume on 2 ranks did not reproduce the uninterrupted run")
    left = [n for n in os.listdir(parted) if ".tmp" in n]
    if left:
        sys.exit(f"staging left behind: {left}")

    # 2 ranks: a stopped rank (SIGSTOP) does not hang the job: within --mpi-timeout the other
    # rank ends it with one line naming the wait, and the run resumes from its checkpoint
    stopped = os.path.join(root, "stopped")
    job = subprocess.Popen(mpi(2) + ["train", "--run", stopped, "--epochs", "500",
                                     "--mpi-timeout", "5"] + TINY,
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    while job.poll() is None and (not os.path.exists(os.path.join(stopped, "progress.csv"))
                                  or len(progress(stopped)) < 3):
        time.sleep(0.05)
    rank1 = rank_process(job.pid, 1)
    if job.poll() is not None or rank1 is None:
        sys.exit(f"the 2-rank run to stop ended early or has no rank 1 (exit {job.poll()})")
    os.kill(rank1, signal.SIGSTOP)
    started = time.time()
    try:
        _, err = job.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        os.kill(rank1, signal.SIGKILL)
        job.kill()
        sys.exit("a stopped rank hung the 2-rank job for 120 s")
    waited = time.time() - started
    # rank 0's line; the stopped rank, continued by mpirun only to be ended, may say the same
    timeout_lines = [l for l in err.splitlines() if "--mpi-timeout 5" in l]
    if job.returncode == 0 or not any(l.startswith("cfgail: error: rank 0 waited") for l in timeout_lines) \
            or not all("cfgail train --resume " + stopped in l for l in timeout_lines):
        sys.exit(f"a stopped rank did not end the job with one clear line (exit "
                 f"{job.returncode}):\n{err}")
    if os.path.exists(f"/proc/{rank1}") and open(f"/proc/{rank1}/stat").read().split()[2] != "Z":
        os.kill(rank1, signal.SIGKILL)
        sys.exit("the stopped rank was left running after the job ended")
    epochs_then = len(progress(stopped)) - 1
    run(mpi(2) + ["train", "--resume", stopped, "--stop-after", "1", "--quiet"])
    if len(progress(stopped)) - 1 != epochs_then + 1:
        sys.exit("the timed-out run did not resume from its checkpoint")
    print(f"a stopped rank ended the 2-rank job {waited:.0f} s after the stop (--mpi-timeout 5)")

    # 2 ranks learn FetchReach with her within the one-process test's budget
    reach = os.path.join(root, "reach")
    run(mpi(2) + ["train", "--run", reach, "--env", "FetchReach", "--method", "her", "--seed", "1",
                  "--epochs", "3", "--set", "cycles=10", "--set", "test_episodes=20", "--quiet"])
    evaluated = json.loads(run([binary, "eval", reach, "--episodes", "50", "--seed", "12345",
                                "--json"]).stdout)
    print(f"her on FetchReach, 2 ranks, 3 epochs of 10 cycles: success {evaluated['success_rate']:.2f}"
          f" over 50 episodes (kill of rank 1 {'done' if killed else 'missed: the run ended first'})")
    if evaluated["success_rate"] < 0.9:
        sys.exit("2 ranks did not learn FetchReach")
    # the other one-process readers of a run open a run of several ranks too
    frames = os.path.join(root, "frames")
    run([binary, "render", reach, "--episodes", "1", "--frames", frames])
    if not os.listdir(frames):
        sys.exit("cfgail render wrote no frames of a 2-rank run")


if __name__ == "__main__":
    main()
