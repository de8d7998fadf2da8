"""cfgail in a Python user's own stack (the pinned .venv of scripts/setup.sh):
- Minari: a dataset that `cfgail demos` writes, placed under MINARI_DATASETS_PATH at the path its
  metadata's dataset_id names, loads with Minari's own `minari.load_dataset`, and every array
  equals what cfgail reads (observations, actions, rewards, terminations, truncations,
  infos["success"]), with the episode and step counts and the env spec;
- Gymnasium: `gymnasium.make("cfgail/<task>-v0")` for the four tasks gives real gymnasium.spaces,
  passes Gymnasium's env checker, truncates at 50 steps, computes what cfgail.make's env computes
  for the same seed and actions, and works under the standard wrappers and a sync vector env;
  render_mode="rgb_array" draws frames of the current state, several envs in turn, and
  Gymnasium's RecordVideo writes them as one MP4 per episode;
- Gymnasium-Robotics: its own Fetch envs reset goals and objects over the ranges cfgail's do,
  compute the same rewards, and the stateless experts succeed on them;
- Minari's DataCollector around `cfgail/FetchReach-v0` records a dataset that `cfgail inspect`
  reads and `cfgail train --demos` trains on.

usage: .venv/bin/python stack_test.py CFGAIL_BINARY   (PYTHONPATH holds build/python)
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


class DataCollectorTest(unittest.TestCase):
    def test_a_dataset_minari_records_around_a_cfgail_env_trains(self):
        import gymnasium
        import minari

        with tempfile.TemporaryDirectory(prefix="cfgail_collector_test_") as root:
            os.environ["MINARI_DATASETS_PATH"] = root
            # the scripted expert acting through Minari's DataCollector (infos not recorded: a
            # Fetch reset's info has no is_success, which the collector refuses)
            env = minari.DataCollector(gymnasium.make("cfgail/FetchReach-v0"))
            expert = cfgail.expert(env.unwrapped._env)
            for seed in range(3):
                obs, _ = env.reset(seed=seed)
                expert.reset()
                done = False
                while not done:
                    obs, _, terminated, truncated, _ = env.step(expert.act(obs).astype(np.float32))
                    done = terminated or truncated
            env.create_dataset(dataset_id="cfgail/FetchReach/collected-v0",
                               algorithm_name="scripted", author="stack_test")
            dataset = os.path.join(root, "cfgail", "FetchReach", "collected-v0")
            summary = json.loads(subprocess.run(
                [BINARY, "inspect", dataset, "--env", "FetchReach", "--json"], check=True,
                capture_output=True, text=True).stdout)
            self.assertEqual((summary["episodes"], summary["steps"]), (3, 150))
            self.assertEqual(summary["success_rate"], 1.0)  # from the last sparse reward
            run = os.path.join(root, "run")
            trained = subprocess.run(
                [BINARY, "train", "--env", "FetchReach", "--method", "goalgail", "--demos", dataset,
                 "--run", run, "--epochs", "1", "--set", "cycles=1", "--set", "updates_per_cycle=2",
                 "--set", "test_episodes=1", "--quiet"], capture_output=True, text=True)
            self.assertEqual(trained.returncode, 0, trained.stderr)
            with open(os.path.join(run, "config.json")) as f:
                self.assertEqual(json.load(f)["num_demos"], 3)


class GymnasiumTest(unittest.TestCase):
    def test_every_task_is_a_gymnasium_env(self):
        import gymnasium
        from gymnasium import spaces
        from gymnasium.utils.env_checker import check_env

        for task in cfgail.env_names():
            env = gymnasium.make(f"cfgail/{task}-v0")
            self.assertIsInstance(env.observation_space, spaces.Dict)
            self.assertIsInstance(env.action_space, spaces.Box)
            self.assertEqual(env.action_space.dtype, np.float32)
            self.assertEqual(env.spec.max_episode_steps, 50)
            check_env(env.unwrapped, skip_render_check=True)
            # the same seed and actions: what cfgail.make's env computes, then the time limit
            plain = cfgail.make(task)
            obs, _ = env.reset(seed=11)
            expected, _ = plain.reset(seed=11)
            env.action_space.seed(5)
            for t in range(50):
                action = env.action_space.sample()
                obs, reward, terminated, truncated, info = env.step(action)
                expected, expected_reward, _, _, expected_info = plain.step(action)
                for key in expected:
                    np.testing.assert_array_equal(obs[key], expected[key], err_msg=f"{task} t={t}")
                self.assertEqual(reward, expected_reward)
                self.assertEqual(info["is_success"], expected_info["is_success"])
                self.assertFalse(terminated)
                self.assertEqual(truncated, t == 49, f"{task} t={t}")
                self.assertEqual(env.unwrapped.compute_reward(
                    obs["achieved_goal"], obs["desired_goal"], info), reward)

    def test_wrappers_and_vector_envs(self):
        import gymnasium

        env = gymnasium.wrappers.RecordEpisodeStatistics(
            gymnasium.wrappers.FlattenObservation(gymnasium.make("cfgail/FetchReach-v0")))
        obs, _ = env.reset(seed=0)
        self.assertEqual(obs.shape, (10 + 3 + 3,))
        steps, done = 0, False
        while not done:
            obs, _, terminated, truncated, info = env.step(env.action_space.sample())
            steps, done = steps + 1, terminated or truncated
        self.assertEqual((steps, info["episode"]["l"]), (50, 50))
        vector = gymnasium.make_vec("cfgail/FetchPush-v0", num_envs=2, vectorization_mode="sync")
        obs, _ = vector.reset(seed=1)
        obs, rewards, _, _, _ = vector.step(vector.action_space.sample())
        self.assertEqual(obs["observation"].shape, (2, 25))
        self.assertEqual(rewards.shape, (2,))
        # a seeded env without further seeds repeats its episodes
        a, b = gymnasium.make("cfgail/FetchSlide-v0"), gymnasium.make("cfgail/FetchSlide-v0")
        a.reset(seed=3)
        b.reset(seed=3)
        np.testing.assert_array_equal(a.reset()[0]["desired_goal"], b.reset()[0]["desired_goal"])

    def test_record_video_writes_each_episode(self):
        # Gymnasium's RecordVideo (moviepy) over the rgb_array frames: one MP4 per episode, of the
        # reset's frame and one per step at the env's render_fps
        import gymnasium
        import imageio_ffmpeg

        with tempfile.TemporaryDirectory(prefix="cfgail_video_test_") as folder:
            env = gymnasium.wrappers.RecordVideo(
                gymnasium.make("cfgail/FetchReach-v0", render_mode="rgb_array", width=64,
                               height=48),
                video_folder=folder, episode_trigger=lambda episode: True, disable_logger=True)
            for seed in (0, 1):
                env.reset(seed=seed)
                done = False
                while not done:
                    _, _, terminated, truncated, _ = env.step(env.action_space.sample())
                    done = terminated or truncated
            env.close()
            videos = sorted(os.listdir(folder))
            self.assertEqual(videos, ["rl-video-episode-0.mp4", "rl-video-episode-1.mp4"])
            frames, seconds = imageio_ffmpeg.count_frames_and_secs(os.path.join(folder, videos[0]))
            self.assertEqual(frames, 51)
            self.assertAlmostEqual(seconds, 51 / env.metadata["render_fps"], delta=0.05)

    def test_rgb_array_frames_show_the_state(self):
        import gymnasium
        from gymnasium.utils.env_checker import check_env

        env = gymnasium.make("cfgail/FetchPush-v0", render_mode="rgb_array", width=96, height=64)
        check_env(env.unwrapped)  # its render check included
        env.reset(seed=0)
        first = env.render()
        self.assertEqual((first.shape, first.dtype), ((64, 96, 3), np.uint8))
        self.assertGreater(first.std(), 10.0)  # a scene, not a blank frame
        np.testing.assert_array_equal(env.render(), first)  # the same state, the same frame
        # the goal's red sphere is drawn: another seed's goal moves red pixels
        other = gymnasium.make("cfgail/FetchPush-v0", render_mode="rgb_array", width=96, height=64)
        other.reset(seed=1)
        red = lambda f: (f[..., 0] > 150) & (f[..., 1] < 80) & (f[..., 2] < 80)
        self.assertGreater(red(first).sum(), 0)
        self.assertTrue((red(first) != red(other.render())).any())
        # two envs' renderers in turn: each frame is its own env's
        np.testing.assert_array_equal(env.render(), first)
        for _ in range(10):
            env.step(np.array([1.0, 0.0, 0.0, 0.0], np.float32))
        self.assertGreater(np.abs(env.render().astype(int) - first).sum(), 0)
        # a sync vector env renders every sub-env
        vector = gymnasium.make_vec("cfgail/FetchReach-v0", num_envs=2, vectorization_mode="sync",
                                    render_mode="rgb_array", width=32, height=32)
        vector.reset(seed=2)
        frames = vector.render()
        self.assertEqual([f.shape for f in frames], [(32, 32, 3)] * 2)
        # a mode it does not draw is refused (gymnasium.make itself turns "human" into its
        # HumanRendering wrapper around rgb_array)
        from cfgail.gymnasium_env import FetchEnv
        with self.assertRaisesRegex(ValueError, "render_mode 'ansi'"):
            FetchEnv("FetchReach", render_mode="ansi")


class GymnasiumRoboticsTest(unittest.TestCase):
    """cfgail's tasks against Gymnasium-Robotics' own Fetch envs (PyPI's MuJoCo): the same reset
    ranges, the same reward, and the stateless experts succeed on theirs as on ours
    (experiments/gr_fidelity.py measures the same on 100 episodes)."""

    GR_ID = {"FetchReach": "FetchReach-v4", "FetchPush": "FetchPush-v4",
             "FetchPickAndPlace": "FetchPickAndPlace-v4", "FetchSlide": "FetchSlide-v4"}

    @staticmethod
    def resets(env, what, seeds=100):
        """[seeds, 3] goals (what="goal") or object positions at reset of seeds 0.."""
        obs = [env.reset(seed=s)[0] for s in range(seeds)]
        return np.array([o["desired_goal"] if what == "goal" else o["observation"][3:6]
                         for o in obs])

    def test_agrees_with_gymnasium_robotics(self):
        import gymnasium
        import gymnasium_robotics

        gymnasium.register_envs(gymnasium_robotics)
        rng = np.random.default_rng(0)
        for task in cfgail.env_names():
            ours, theirs = cfgail.make(task), gymnasium.make(self.GR_ID[task]).unwrapped
            # reset ranges: each coordinate's extremes over 100 seeds within 2 cm of theirs
            # (a range 5 cm off, or a shifted centre, fails)
            for what in ("goal",) if task == "FetchReach" else ("goal", "object"):
                a, b = self.resets(ours, what), self.resets(theirs, what)
                np.testing.assert_allclose(a.min(0), b.min(0), atol=0.02, err_msg=f"{task} {what}")
                np.testing.assert_allclose(a.max(0), b.max(0), atol=0.02, err_msg=f"{task} {what}")
            # the reward on the same pairs, around the success distance
            achieved = rng.uniform(1.0, 1.6, (2000, 3))
            desired = achieved + rng.uniform(-0.06, 0.06, achieved.shape)
            r_ours = ours.compute_reward(achieved, desired, {})
            np.testing.assert_array_equal(r_ours, theirs.compute_reward(achieved, desired, {}),
                                          err_msg=task)
            self.assertTrue(0.1 < (r_ours == 0).mean() < 0.9, task)
            # the stateless expert reaches the goal on their env (FetchSlide's plain striker
            # succeeds on neither: its planning expert needs cfgail's simulator)
            if task != "FetchSlide":
                expert, wins = cfgail.expert(task), 0
                for seed in range(10):
                    obs, _ = theirs.reset(seed=seed)
                    for _ in range(50):
                        obs, _, _, _, info = theirs.step(expert.act(obs))
                    wins += info["is_success"]
                self.assertGreaterEqual(wins, 9, task)


if __name__ == "__main__":
    BINARY = os.path.abspath(sys.argv.pop(1))
    unittest.main()
