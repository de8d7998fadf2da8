"""Bad inputs to the cfgail command line, as a table. Each row runs one command in a fresh folder
(also its working directory) laid out with the fixtures it names, and expects:
  - the exit code (1 for bad input),
  - exactly one stderr line (progress lines aside), matching the row's pattern,
  - no file or folder left that was not there before, and every file that was there
    byte-identical (SHA-256) afterwards.

usage: bad_inputs_test.py CFGAIL_BINARY [PATTERN]   (PATTERN: only the rows whose name it matches)

To add rows (train, eval, bench, ...), append to ROWS; a row needing a new fixture adds it to
FIXTURES. Row keys:
  name    unique, shown in the report
  args    the command line after `cfgail`, split like a shell; {dir} is the row's folder
  stderr  a regular expression the one stderr line must contain (re.search)
  setup   fixture names, laid out in order (see FIXTURES)
  exit    expected exit code, 1 unless given
  tmpfs   True: the row's folder is a 64 KiB tmpfs (root only; skipped with a message otherwise)
  timeout seconds the command may take, 300 unless given (a row that would hang gives less)
"""
import gzip
import hashlib
import json
import os
import re
import shlex
import shutil
import stat
import subprocess
import sys
import tempfile

import h5py

H5 = "dataset/data/main_data.hdf5"
META = "dataset/data/metadata.json"
DEMOS = "demos --env FetchReach --episodes 1 --out"

ROWS = [
    # cfgail demos: arguments
    dict(name="demos unknown env", args="demos --env FetchJump --episodes 2 --out {dir}/out",
         stderr=r"FetchJump"),
    dict(name="demos zero episodes", args="demos --env FetchReach --episodes 0 --out {dir}/out",
         stderr=r"--episodes must be a positive integer, got 0"),
    dict(name="demos negative episodes", args="demos --episodes -2 --out {dir}/out",
         stderr=r"--episodes must be a positive integer, got -2"),
    # cfgail demos: outputs it must not replace
    dict(name="demos over a foreign data/", args=DEMOS + " {dir}/out", setup=["foreign_data"],
         stderr=r"out/data: exists and is not a dataset written by cfgail; not replaced"),
    dict(name="demos --force over a foreign data/", args=DEMOS + " {dir}/out --force",
         setup=["foreign_data"], stderr=r"out/data: exists and is not a dataset written by cfgail"),
    dict(name="demos --out . over ./data", args=DEMOS + " .", setup=["cwd_data"],
         stderr=r"^cfgail: error: \./data: exists and is not a dataset written by cfgail"),
    dict(name="demos over a Minari dataset", args=DEMOS + " {dir}/dataset --force",
         setup=["dataset", "not_ours"],
         stderr=r"dataset/data: exists and is not a dataset written"),
    dict(name="demos over own dataset without --force", args=DEMOS + " {dir}/dataset",
         setup=["dataset"],
         stderr=r"dataset/data: a dataset exists already; not replaced \(--force"),
    dict(name="demos onto a file", args=DEMOS + " {dir}/out", setup=["out_file"],
         stderr=r"out: exists and is not a folder"),
    dict(name="demos under a file", args=DEMOS + " {dir}/out/sub", setup=["out_file"],
         stderr=r"out/sub: cannot write dataset \(Not a directory\)"),
    dict(name="demos name too long", args=DEMOS + " {dir}/" + "n" * 256,
         stderr=r"File name too long"),
    dict(name="demos on a full disk", args="demos --env FetchReach --episodes 40 --out {dir}/out",
         tmpfs=True, stderr=r"main_data.hdf5: .*No space left on device"),
    # cfgail inspect: folders and files
    dict(name="inspect missing folder", args="inspect {dir}/nothing",
         stderr=r"nothing: missing \(expected a dataset folder\)"),
    dict(name="inspect a file", args="inspect {dir}/out", setup=["out_file"],
         stderr=r"out: missing \(expected a dataset folder\)"),
    dict(name="inspect folder without data/", args="inspect {dir}", stderr=r"/data: missing"),
    dict(name="inspect without metadata.json", args="inspect {dir}/dataset",
         setup=["dataset", "no_metadata"], stderr=r"metadata.json: missing"),
    dict(name="inspect without main_data.hdf5", args="inspect {dir}/dataset",
         setup=["dataset", "no_hdf5"], stderr=r"main_data.hdf5: missing"),
    dict(name="inspect main_data.hdf5 a folder", args="inspect {dir}/dataset",
         setup=["dataset", "hdf5_folder"], stderr=r"main_data.hdf5: missing"),
    # cfgail inspect: damaged files
    dict(name="inspect garbage hdf5", args="inspect {dir}/dataset", setup=["dataset", "garbage"],
         stderr=r"main_data.hdf5: damaged \(sha256 [0-9a-f]{64}, but .*metadata.json records"),
    dict(name="inspect flipped byte", args="inspect {dir}/dataset", setup=["dataset", "flip"],
         stderr=r"main_data.hdf5: damaged \(sha256"),
    dict(name="inspect garbage hdf5 without checksum", args="inspect {dir}/dataset",
         setup=["dataset", "not_ours", "garbage"], stderr=r"main_data.hdf5: not a readable HDF5"),
    dict(name="inspect 10^7 declared steps never written", args="inspect {dir}/dataset",
         setup=["dataset", "declared_steps"],
         stderr=r"episode_0/observations/observation: declares \[10000001, 10\] values \(800 MB\) "
                r"but stores 0 bytes; expected every value written"),
    # cfgail inspect, train --demos: parts of a checksummed file stored elsewhere
    dict(name="inspect an external link to a FIFO", args="inspect {dir}/dataset", timeout=30,
         setup=["dataset", "external_link"],
         stderr=r"main_data.hdf5: episode_0/actions: an external link; expected a group or "
                r"dataset of this file"),
    dict(name="train --demos with an external link to a FIFO", timeout=30,
         args="train --env FetchReach --demos {dir}/dataset --run {dir}/new",
         setup=["dataset", "external_link"], stderr=r"episode_0/actions: an external link"),
    dict(name="inspect a soft link", args="inspect {dir}/dataset", timeout=30,
         setup=["dataset", "soft_link"], stderr=r"episode_0/actions: a soft link"),
    dict(name="inspect external raw storage on a FIFO", args="inspect {dir}/dataset", timeout=30,
         setup=["dataset", "external_storage"],
         stderr=r"episode_0/actions: its values are stored in other files; expected them in "
                r"this file"),
    dict(name="inspect truncated hdf5 without checksum", args="inspect {dir}/dataset",
         setup=["dataset", "not_ours", "truncate"], stderr=r"main_data.hdf5: "),
    dict(name="inspect empty hdf5 without checksum", args="inspect {dir}/dataset",
         setup=["dataset", "not_ours", "empty_hdf5"], stderr=r"main_data.hdf5: not a readable"),
    dict(name="inspect damaged superblock without checksum", args="inspect {dir}/dataset",
         setup=["dataset", "not_ours", "superblock"], stderr=r"main_data.hdf5: "),
    dict(name="inspect metadata not JSON", args="inspect {dir}/dataset",
         setup=["dataset", "json_garbage"], stderr=r"metadata.json: not valid JSON"),
    dict(name="inspect metadata missing key", args="inspect {dir}/dataset",
         setup=["dataset", "json_no_total_steps"], stderr=r"metadata.json: key 'total_steps'"),
    dict(name="inspect metadata checksum not hex", args="inspect {dir}/dataset",
         setup=["dataset", "json_bad_sha"], stderr=r"main_data_sha256' expected 64 hex digits"),
    dict(name="inspect dataset without episodes", args="inspect {dir}/dataset",
         setup=["dataset", "json_no_episodes"],
         stderr=r"metadata.json: the dataset has no episodes"),
    dict(name="inspect total_steps disagrees", args="inspect {dir}/dataset",
         setup=["dataset", "json_steps_99"], stderr=r"holds 100 steps, but .* total_steps 99"),
    # cfgail inspect: the wrong task
    dict(name="inspect --env other task", args="inspect {dir}/dataset --env FetchPush",
         setup=["dataset"], stderr=r"recorded on 'FetchReach-v4', expected env 'FetchPush'"),
    # cfgail train: the config, numbers read strictly
    dict(name="train fractional epochs", args="train --run {dir}/r --set epochs=1.9",
         stderr=r"'epochs' must be an integer in \[-2147483648, 2147483647\], got 1.9"),
    dict(name="train batch size beyond int", args="train --run {dir}/r --set batch_size=99999999999",
         stderr=r"'batch_size' must be an integer in"),
    dict(name="train sigma overflow", args="train --run {dir}/r --set scm.cf_sigma=1e999",
         stderr=r"'scm.cf_sigma' must be a finite number within float32's range .*, got \"1e999\""),
    dict(name="train a learning rate beyond float32", args="train --run {dir}/r --set ddpg.actor_lr=1e39",
         stderr=r"'ddpg.actor_lr' must be a finite number within float32's range \(\|x\| <= 3.4e38\), got 1e\+39"),
    dict(name="train a reward_clip beyond float32",
         args="train --run {dir}/r --set discriminator.reward_clip=1e300",
         stderr=r"'discriminator.reward_clip' must be a finite number within float32's range"),
    dict(name="train negative seed", args="train --run {dir}/r --seed -1", stderr=r"--seed"),
    dict(name="train a seed beyond 64 bits", args="train --run {dir}/r --seed 18446744073709551616",
         stderr=r"--seed: expected an integer from 0 to 18446744073709551615, "
                r"got 18446744073709551616"),
    dict(name="demos a seed beyond 64 bits", args=DEMOS + " {dir}/out --seed 99999999999999999999",
         stderr=r"--seed: expected an integer from 0 to 18446744073709551615"),
    dict(name="train networks beyond the memory", args="train --run {dir}/r --set ddpg.hidden=[100000,100000]",
         stderr=r"^cfgail: error: ddpg.hidden=\[100000,100000\]: the run needs about \d.* of memory "
                r"\(this key .*\), and .* is available \("),
    dict(name="train a thousand threads", args="train --run {dir}/r --threads 1000",
         stderr=r"'threads' must be an integer in \[1, 256\], got 1000"),
    dict(name="train zero demos", args="train --run {dir}/r --num-demos 0",
         stderr=r"'num_demos' must be an integer in \[1, 100000\]"),
    dict(name="train unknown key", args="train --run {dir}/r --set epochz=3",
         stderr=r"unknown key 'epochz'"),
    dict(name="train unknown preset", args="train --run {dir}/r --preset goalgail-author",
         stderr=r"unknown preset 'goalgail-author': expected one of goalgail-authors"),
    dict(name="train preset of another method",
         args="train --run {dir}/r --method her --preset goalgail-authors",
         stderr=r"preset 'goalgail-authors' is for the methods goalgail, cf-goalgail, not her"),
    dict(name="train preset not a name", args="train --run {dir}/r --set preset=3",
         stderr=r"--set 'preset=3': expected a preset name"),
    dict(name="train unknown method", args="train --run {dir}/r --method ppo",
         stderr=r"'method' must be one of her, goalgail, cf-goalgail"),
    dict(name="train demos of another task",
         args="train --env FetchPush --demos {dir}/dataset --run {dir}/new/r", setup=["dataset"],
         stderr=r"expected env 'FetchPush'"),
    dict(name="train on a full disk",
         args="train --env FetchReach --method her --epochs 1 --set cycles=1 --run {dir}/r",
         tmpfs=True, stderr=r"No space left on device"),
    # cfgail train: run directories it must not take over
    dict(name="train into a run", args="train --run {dir}/run", setup=["run"],
         stderr=r"run: already holds a run; continue it with --resume"),
    dict(name="train into a foreign folder", args="train --run {dir}/out", setup=["foreign_data"],
         stderr=r"out: not empty and not a cfgail run \(no config.json; holds data\)"),
    # cfgail train --resume: what it continues, and damaged checkpoints
    dict(name="resume with --set", args="train --resume {dir}/run --set cycles=3", setup=["run"],
         stderr=r"--set would change the run \(only --epochs, --stop-after, --quiet and "
                r"--mpi-timeout apply\)"),
    dict(name="resume with --seed", args="train --resume {dir}/run --seed 5", setup=["run"],
         stderr=r"--seed would change the run"),
    dict(name="resume a folder without a run", args="train --resume {dir}",
         stderr=r"not a cfgail run \(no config.json\)"),
    dict(name="resume a flipped byte in ddpg.pt", args="train --resume {dir}/run",
         setup=["run", "flip_ddpg"], stderr=r"ddpg.pt: damaged \(its SHA-256 differs"),
    dict(name="resume a bad torch_rng", args="train --resume {dir}/run",
         setup=["run", "bad_torch_rng"], stderr=r"'torch_rng' must be an even number of"),
    dict(name="resume a row without success", args="train --resume {dir}/run",
         setup=["run", "row_without_success"],
         stderr=r"progress row 1 must be an object of numbers with 'test/success_rate'"),
    dict(name="resume another run's checkpoint", args="train --resume {dir}/run",
         setup=["run", "another_run_id"],
         stderr=r"state.json: the checkpoint of another run \(run id '[0-9a-f]{16}', this run's "
                r"run.json says '0123456789abcdef'\)"),
    dict(name="resume a checkpoint without hashes", args="train --resume {dir}/run",
         setup=["run", "no_hashes"], stderr=r"state.json: names no file hashes \('files'\)"),
    dict(name="resume a bad reward samples row", args="train --resume {dir}/run",
         setup=["run", "bad_samples_row"],
         stderr=r"samples.csv.gz: row 2 is 'x,policy,1': expected epoch,source,d"),
    dict(name="resume a run.json that is an array", args="train --resume {dir}/run",
         setup=["run", "run_json_array"], stderr=r"run.json: expected a JSON object"),
    dict(name="resume epoch 1e12", args="train --resume {dir}/run", setup=["run", "epoch_1e12"],
         stderr=r"key 'epoch' must be an integer from -2147483648 to 2147483647, got 1000000000000"),
    dict(name="resume epoch 1.5", args="train --resume {dir}/run", setup=["run", "epoch_1_5"],
         stderr=r"key 'epoch' must be an integer .* got 1.5"),
    dict(name="resume episodes 1e30", args="train --resume {dir}/run",
         setup=["run", "episodes_1e30"], stderr=r"key 'episodes' must be an integer .* got 1e\+30"),
    dict(name="resume --epochs -5", args="train --resume {dir}/run --epochs -5", setup=["run"],
         stderr=r"--epochs must be a positive integer, got -5"),
    # cfgail eval and bench: arguments
    dict(name="eval zero episodes", args="eval {dir}/run --episodes 0", setup=["run"],
         stderr=r"--episodes must be positive, got 0"),
    # cfgail render and demos --video: runs, arguments and outputs
    dict(name="render a folder without a run", args="render {dir}",
         stderr=r"not a cfgail run \(no config.json\)"),
    dict(name="render zero episodes", args="render {dir}/run --episodes 0", setup=["run"],
         stderr=r"--episodes must be a positive integer, got 0"),
    dict(name="render a flipped byte in ddpg.pt", args="render {dir}/run --out {dir}/v.mp4",
         setup=["run", "flip_ddpg"], stderr=r"ddpg.pt: damaged \(its SHA-256 differs"),
    dict(name="render under a file", args="render {dir}/run --out {dir}/out/v.mp4",
         setup=["run", "out_file"], stderr=r"out/v.mp4: .*/out is not a folder"),
    dict(name="render to an avi", args="render {dir}/run --out {dir}/v.avi", setup=["run"],
         stderr=r"v.avi: expected a video path ending in .mp4"),
    dict(name="render odd width", args="render {dir}/run --width 481", setup=["run"],
         stderr=r"--width 481: expected an even number of pixels from 16 to 4096"),
    dict(name="render unknown camera", args="render {dir}/run --camera top --out {dir}/v.mp4",
         setup=["run"], stderr=r"--camera top: not a camera of FetchReach \(expected one of default,"),
    dict(name="render frames into a full folder", args="render {dir}/run --frames {dir}/out",
         setup=["run", "foreign_data"], stderr=r"out: expected an empty or absent folder"),
    dict(name="demos video to an avi", args=DEMOS + " {dir}/d --video {dir}/v.avi",
         stderr=r"v.avi: expected a video path ending in .mp4"),
    # a video that fails leaves no dataset (a rerun is not refused), and errors name the user's
    # paths, not the staging names
    dict(name="demos --frames on a full disk", args=DEMOS + " {dir}/out --frames {dir}/frames",
         tmpfs=True, stderr=r"^cfgail: error: \S+/frames/frame_\d+\.png: write failed \(No space"),
    dict(name="demos --video, then a full disk for the dataset",
         args="demos --env FetchReach --episodes 40 --out {dir}/out --video {dir}/v.mp4 "
              "--width 16 --height 16",
         tmpfs=True, stderr=r"out/data/main_data.hdf5: write failed \(No space left on device\)"),
    dict(name="bench nan seconds", args="bench env --seconds nan",
         stderr=r"--seconds must be in \(0, 3600\]"),
    dict(name="inspect dims of another task", args="inspect {dir}/dataset --env FetchPush",
         setup=["dataset", "claims_push"],
         stderr=r"metadata.json: FetchPush-v4 has obs 25, goal 3, action 4 dimensions, but the "
                r"dataset's spaces give obs 10"),
]


# fixtures: each lays something out in the row's folder `d`, using the template dataset `t`

def edit_metadata(d, edit):
    path = os.path.join(d, META)
    with open(path) as f:
        metadata = json.load(f)
    edit(metadata)
    with open(path, "w") as f:
        json.dump(metadata, f, indent=2)


def edit_hdf5(d, edit):
    edit_file(os.path.join(d, H5), edit)


def edit_file(path, edit):
    with open(path, "rb") as f:
        data = bytearray(f.read())
    with open(path, "wb") as f:
        f.write(edit(data))


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def flip_middle(data):
    data[len(data) // 2] ^= 0x10
    return data


def damage_superblock(data):
    data[8:40] = bytes(range(200, 232))
    return data


def edit_state(d, edit):
    edit_json(os.path.join(d, "run", "checkpoint", "state.json"), edit)


def edit_json(path, edit):
    with open(path) as f:
        value = json.load(f)
    edit(value)
    with open(path, "w") as f:
        json.dump(value, f)


def write_bytes(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)


def relink_hdf5(d, edit):
    """edit(h5py file) on the row's main_data.hdf5, then its checksum recorded in metadata.json
    again: the file is exactly what metadata.json vouches for."""
    with h5py.File(os.path.join(d, H5), "r+") as f:
        edit(f)
    with open(os.path.join(d, H5), "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    edit_metadata(d, lambda m: m.update(main_data_sha256=sha))


def actions_elsewhere(f, kind, d):
    """Replaces episode_0/actions by `kind`: an external link or external raw storage naming the
    FIFO d/fifo (a reader that follows it blocks forever), or a soft link."""
    actions = f["episode_0/actions"][()]
    del f["episode_0/actions"]
    if kind == "external_link":
        os.mkfifo(os.path.join(d, "fifo"))
        f["episode_0/actions"] = h5py.ExternalLink("fifo", "/actions")
    elif kind == "soft_link":
        f["episode_0/actions"] = h5py.SoftLink("/episode_1/actions")
    else:
        os.mkfifo(os.path.join(d, "fifo"))
        f.create_dataset("episode_0/actions", shape=actions.shape, dtype=actions.dtype,
                         external=[("fifo", 0, actions.nbytes)])


def declare_unwritten_steps(d):
    """episode_0 declares 10^7 steps (the env spec allows them) with an observation dataset of
    that shape whose chunks were never written: a few KB that would read as 800 MB of fill values."""
    def declare(f):
        episode = f["episode_0"]
        episode.attrs["total_steps"] = 10**7
        del episode["observations/observation"]
        episode.create_dataset("observations/observation", shape=(10**7 + 1, 10), dtype="f8",
                               chunks=(4096, 10))

    def allow(metadata):
        spec = json.loads(metadata["env_spec"])
        spec["max_episode_steps"] = 10**7
        metadata["env_spec"] = json.dumps(spec)
        metadata["total_steps"] += 10**7 - 50

    relink_hdf5(d, declare)
    edit_metadata(d, allow)


def claim_push(metadata):
    metadata["env_spec"] = metadata["env_spec"].replace("FetchReach-v4", "FetchPush-v4")


FIXTURES = {
    "dataset": lambda d, t: shutil.copytree(t, os.path.join(d, "dataset")),
    "foreign_data": lambda d, t: write(os.path.join(d, "out", "data", "notes.txt"), "mine\n"),
    "cwd_data": lambda d, t: write(os.path.join(d, "data", "notes.txt"), "mine\n"),
    "out_file": lambda d, t: write(os.path.join(d, "out"), "a file\n"),
    "not_ours": lambda d, t: edit_metadata(
        d, lambda m: [m.pop("written_by"), m.pop("main_data_sha256")]),
    "no_metadata": lambda d, t: os.remove(os.path.join(d, META)),
    "no_hdf5": lambda d, t: os.remove(os.path.join(d, H5)),
    "hdf5_folder": lambda d, t: [os.remove(os.path.join(d, H5)), os.mkdir(os.path.join(d, H5))],
    "garbage": lambda d, t: edit_hdf5(d, lambda data: b"this is not an HDF5 file"),
    "flip": lambda d, t: edit_hdf5(d, flip_middle),
    "truncate": lambda d, t: edit_hdf5(d, lambda data: data[:len(data) // 2]),
    "empty_hdf5": lambda d, t: edit_hdf5(d, lambda data: b""),
    "superblock": lambda d, t: edit_hdf5(d, damage_superblock),
    "json_garbage": lambda d, t: write(os.path.join(d, META), '{"dataset_id": '),
    "json_no_total_steps": lambda d, t: edit_metadata(d, lambda m: m.pop("total_steps")),
    "json_bad_sha": lambda d, t: edit_metadata(d, lambda m: m.update(main_data_sha256="abc")),
    "json_no_episodes": lambda d, t: edit_metadata(
        d, lambda m: m.update(total_episodes=0, total_steps=0)),
    "json_steps_99": lambda d, t: edit_metadata(d, lambda m: m.update(total_steps=99)),
    "claims_push": lambda d, t: edit_metadata(d, claim_push),
    "external_link": lambda d, t: relink_hdf5(d, lambda f: actions_elsewhere(f, "external_link", d)),
    "soft_link": lambda d, t: relink_hdf5(d, lambda f: actions_elsewhere(f, "soft_link", d)),
    "external_storage": lambda d, t: relink_hdf5(d, lambda f: actions_elsewhere(f, "storage", d)),
    "declared_steps": lambda d, t: declare_unwritten_steps(d),
    # a finished one-epoch FetchReach her run (made beside the template dataset)
    "run": lambda d, t: shutil.copytree(os.path.join(os.path.dirname(t), "run"),
                                        os.path.join(d, "run")),
    "flip_ddpg": lambda d, t: edit_file(os.path.join(d, "run", "checkpoint", "ddpg.pt"), flip_middle),
    "bad_torch_rng": lambda d, t: edit_state(d, lambda s: s.update(torch_rng="zz")),
    "another_run_id": lambda d, t: edit_json(os.path.join(d, "run", "run.json"),
                                             lambda r: r.update(run_id="0123456789abcdef")),
    "epoch_1e12": lambda d, t: edit_state(d, lambda s: s.update(epoch=10**12)),
    "epoch_1_5": lambda d, t: edit_state(d, lambda s: s.update(epoch=1.5)),
    "episodes_1e30": lambda d, t: edit_state(d, lambda s: s.update(episodes=1e30)),
    "no_hashes": lambda d, t: edit_state(d, lambda s: s.pop("files")),
    "bad_samples_row": lambda d, t: write_bytes(
        os.path.join(d, "run", "rewards", "samples.csv.gz"),
        gzip.compress(b"epoch,source,d\n1,expert,0.5\nx,policy,1\n")),
    "run_json_array": lambda d, t: write(os.path.join(d, "run", "run.json"), "[1]\n"),
    "row_without_success": lambda d, t: edit_state(d, lambda s: s["rows"][0].pop("test/success_rate")),
}

# "<what> N/M  ...  elapsed ...  ETA ..." lines of the progress line, not counted as errors
PROGRESS = re.compile(r"^\S+ \d+/\d+ .* elapsed \S+ +ETA ")


def snapshot(folder):
    """Every entry under `folder`: files with their SHA-256, folders and links as such; a run's
    .lock (the lock file, which holds the last holder's PID) aside."""
    entries = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + [f for f in files if f != ".lock"]:
            path = os.path.join(root, name)
            rel = os.path.relpath(path, folder)
            if os.path.islink(path) or os.path.isdir(path):
                entries[rel] = "folder" if os.path.isdir(path) else "link"
            elif stat.S_ISFIFO(os.stat(path).st_mode):
                entries[rel] = "fifo"
            else:
                with open(path, "rb") as f:
                    entries[rel] = hashlib.sha256(f.read()).hexdigest()
    return entries


def can_mount_tmpfs(probe):
    if os.geteuid() != 0:
        return False
    os.makedirs(probe, exist_ok=True)
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", probe],
                      capture_output=True).returncode != 0:
        return False
    subprocess.run(["umount", probe], check=True)
    return True


def check_row(row, binary, template, folder):
    """Runs one row in `folder` (made, laid out); returns a list of problems."""
    for name in row.get("setup", []):
        FIXTURES[name](folder, template)
    before = snapshot(folder)
    args = [part.replace("{dir}", folder) for part in shlex.split(row["args"])]
    try:
        result = subprocess.run([binary] + args, cwd=folder, capture_output=True, text=True,
                                timeout=row.get("timeout", 300))
    except subprocess.TimeoutExpired:
        return [f"timed out after {row.get('timeout', 300)} s"]
    problems = []
    if result.returncode != row.get("exit", 1):
        problems.append(f"exit code {result.returncode}, expected {row.get('exit', 1)}")
    lines = [l for l in result.stderr.splitlines() if not PROGRESS.match(l)]
    if len(lines) != 1:
        problems.append(f"{len(lines)} stderr lines, expected 1: {lines}")
    elif not re.search(row["stderr"], lines[0]):
        problems.append(f"stderr {lines[0]!r} does not match {row['stderr']!r}")
    after = snapshot(folder)
    for rel in sorted(set(before) | set(after)):
        if before.get(rel) != after.get(rel):
            state = "left behind" if rel not in before else (
                "removed" if rel not in after else "changed")
            problems.append(f"{rel} {state}")
    return problems


def make_template(binary, root):
    """A valid FetchReach dataset of 2 episodes (100 steps) written by cfgail, and beside it a
    one-epoch FetchReach her run (root/run)."""
    template = os.path.join(root, "template")
    subprocess.run([binary, "demos", "--env", "FetchReach", "--episodes", "2", "--out", template],
                   check=True, capture_output=True)
    subprocess.run([binary, "train", "--env", "FetchReach", "--method", "her", "--epochs", "1",
                    "--set", "cycles=1", "--set", "updates_per_cycle=2", "--set", "batch_size=16",
                    "--set", "test_episodes=1", "--run", os.path.join(root, "run"), "--quiet"],
                   check=True, capture_output=True)
    return template


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    binary = os.path.abspath(sys.argv[1])
    names = [row["name"] for row in ROWS]
    assert len(names) == len(set(names)), "row names must be unique"
    rows = [r for r in ROWS if len(sys.argv) == 2 or re.search(sys.argv[2], r["name"])]
    failed = 0
    with tempfile.TemporaryDirectory(prefix="cfgail_bad_inputs_") as root:
        template = make_template(binary, root)
        tmpfs = can_mount_tmpfs(os.path.join(root, "probe"))
        for i, row in enumerate(rows):
            folder = os.path.join(root, f"row{i}")
            os.makedirs(folder)
            if row.get("tmpfs"):
                if not tmpfs:
                    print(f"SKIP  {row['name']}: cannot mount a tmpfs (needs root)")
                    continue
                subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", folder],
                               check=True)
            try:
                problems = check_row(row, binary, template, folder)
            finally:
                if row.get("tmpfs"):
                    subprocess.run(["umount", folder], check=True)
            print(("FAIL  " if problems else "ok    ") + row["name"])
            for problem in problems:
                print(f"        {problem}")
            failed += bool(problems)
    print(f"bad_inputs_test: {len(rows) - failed} of {len(rows)} rows passed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
