"""Reads a dataset written by cfgail with h5py and json only, as Minari would, and exits non-zero
on the first mismatch with the Minari 0.5 layout.

usage: read_with_h5py.py DATASET_DIR EPISODES OBS_DIM TOTAL_STEPS
"""
import json
import math
import sys

import h5py
import numpy as np


def fail(message):
    print(f"read_with_h5py: {message}", file=sys.stderr)
    sys.exit(1)


def expect(condition, message):
    if not condition:
        fail(message)


def check_array(group, name, shape, dtype):
    expect(name in group, f"{group.name}/{name} missing")
    data = group[name]
    expect(isinstance(data, h5py.Dataset), f"{data.name} is not a dataset")
    expect(data.shape == shape, f"{data.name} shape {data.shape}, expected {shape}")
    expect(data.dtype == dtype, f"{data.name} dtype {data.dtype}, expected {dtype}")
    expect(data.chunks is not None, f"{data.name} is not chunked")
    expect(data.maxshape[0] is None, f"{data.name} first dimension is not unlimited")
    return data[()]


def check_episode(file, index, obs_dim):
    name = f"episode_{index}"
    expect(name in file, f"group {name} missing")
    group = file[name]
    expect(int(group.attrs["id"]) == index, f"{name} id {group.attrs['id']}")
    steps = int(group.attrs["total_steps"])
    expect("seed" in group.attrs, f"{name} has no seed")
    observations = group["observations"]
    expect(sorted(observations.keys()) == ["achieved_goal", "desired_goal", "observation"],
           f"{name}/observations keys {sorted(observations.keys())}")
    obs = check_array(observations, "observation", (steps + 1, obs_dim), np.float64)
    check_array(observations, "achieved_goal", (steps + 1, 3), np.float64)
    check_array(observations, "desired_goal", (steps + 1, 3), np.float64)
    check_array(group, "actions", (steps, 4), np.float64)
    check_array(group, "rewards", (steps,), np.float64)
    check_array(group, "terminations", (steps,), np.bool_)
    truncations = check_array(group, "truncations", (steps,), np.bool_)
    success = check_array(group["infos"], "success", (steps + 1,), np.bool_)
    expect(np.isfinite(obs).all(), f"{name} observation not finite")
    expect(bool(truncations[-1]), f"{name} last truncation is not True")
    expect(bool(success[-1]), f"{name} final success is not True")
    return steps


def check_metadata(path, episodes, obs_dim, total_steps):
    with open(path) as f:
        metadata = json.load(f)
    for key in ["dataset_id", "minari_version", "total_episodes", "total_steps", "data_format",
                "observation_space", "action_space", "env_spec", "algorithm_name", "author"]:
        expect(key in metadata, f"metadata.json has no key {key}")
    expect(metadata["minari_version"] == "0.5.3", f"minari_version {metadata['minari_version']}")
    expect(metadata["data_format"] == "hdf5", f"data_format {metadata['data_format']}")
    expect(metadata["total_episodes"] == episodes, f"total_episodes {metadata['total_episodes']}")
    expect(metadata["total_steps"] == total_steps, f"total_steps {metadata['total_steps']}")
    # the spaces deserialise the way minari.serialization.deserialize_space reads them
    observation_space = json.loads(metadata["observation_space"])
    expect(observation_space["type"] == "Dict", "observation_space is not a Dict")
    observation = observation_space["subspaces"]["observation"]
    expect(observation["type"] == "Box" and observation["shape"] == [obs_dim],
           f"observation subspace {observation}")
    low = np.array(observation["low"], dtype=np.dtype(observation["dtype"]))
    expect(low.shape == (obs_dim,) and math.isinf(low[0]) and low[0] < 0, "observation low")
    action_space = json.loads(metadata["action_space"])
    expect(action_space["type"] == "Box" and action_space["dtype"] == "float32",
           f"action_space {action_space}")
    expect(action_space["low"] == [-1.0] * 4 and action_space["high"] == [1.0] * 4,
           "action bounds")
    env_spec = json.loads(metadata["env_spec"])
    expect(env_spec["id"] == "FetchPush-v4", f"env_spec id {env_spec['id']}")
    expect(env_spec["max_episode_steps"] == 50, "env_spec max_episode_steps")


def main():
    if len(sys.argv) != 5:
        fail(__doc__)
    directory, episodes, obs_dim, total_steps = sys.argv[1], *map(int, sys.argv[2:])
    with h5py.File(f"{directory}/data/main_data.hdf5", "r") as file:
        expect(sorted(file.keys()) == sorted(f"episode_{i}" for i in range(episodes)),
               f"groups {sorted(file.keys())}")
        steps = sum(check_episode(file, i, obs_dim) for i in range(episodes))
    expect(steps == total_steps, f"{steps} steps, expected {total_steps}")
    check_metadata(f"{directory}/data/metadata.json", episodes, obs_dim, total_steps)


if __name__ == "__main__":
    main()
