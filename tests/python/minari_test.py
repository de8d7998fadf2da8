"""cfgail in a Python user's own stack (the pinned .venv of scripts/setup.sh): a dataset that
`cfgail demos` writes, placed under MINARI_DATASETS_PATH at the path its metadata's dataset_id
names, loads with Minari's own `minari.load_dataset`, and every array equals what cfgail reads
(observations, actions, rewards, terminations, truncations, infos["success"]), with the episode
and step counts and the env spec.

usage: .venv/bin/python minari_test.py CFGAIL_BINARY   (PYTHONPATH holds build/python)
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import cfgail

BINARY = None


class MinariTest(unittest.TestCase):
    def test_minari_loads_a_cfgail_dataset_as_cfgail_reads_it(self):
        import minari  # the real one, at the pinned version

        with tempfile.TemporaryDirectory(prefix="cfgail_minari_test_") as root:
            ours = os.path.join(root, "push")
            subprocess.run([BINARY, "demos", "--env", "FetchPush", "--episodes", "3", "--seed", "4",
                            "--out", ours], check=True, capture_output=True)
            with open(os.path.join(ours, "data", "metadata.json")) as f:
                dataset_id = json.load(f)["dataset_id"]
            store = os.path.join(root, "minari")
            shutil.copytree(ours, os.path.join(store, *dataset_id.split("/")))
            os.environ["MINARI_DATASETS_PATH"] = store
            theirs = minari.load_dataset(dataset_id)
            read = cfgail.read_dataset(ours)["episodes"]
            self.assertEqual(theirs.total_episodes, 3)
            self.assertEqual(theirs.total_steps, sum(len(e["actions"]) for e in read))
            self.assertEqual(theirs.spec.env_spec.id, "FetchPush-v4")
            self.assertEqual(theirs.spec.env_spec.max_episode_steps, 50)
            episodes = list(theirs.iterate_episodes())
            self.assertEqual(len(episodes), 3)
            for i, (a, b) in enumerate(zip(episodes, read)):
                for key in ("observation", "achieved_goal", "desired_goal"):
                    np.testing.assert_array_equal(a.observations[key], b["observations"][key],
                                                  err_msg=f"episode {i} {key}")
                for key in ("actions", "rewards", "terminations", "truncations"):
                    np.testing.assert_array_equal(getattr(a, key), b[key],
                                                  err_msg=f"episode {i} {key}")
                np.testing.assert_array_equal(a.infos["success"], b["infos"]["success"],
                                              err_msg=f"episode {i} infos['success']")
            # the spaces Minari rebuilds from the metadata hold the data
            self.assertTrue(theirs.spec.action_space.contains(
                episodes[0].actions[0].astype(theirs.spec.action_space.dtype)))
            self.assertEqual(set(theirs.spec.observation_space.spaces),
                             {"observation", "achieved_goal", "desired_goal"})


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    unittest.main()
