"""The Python module against the cfgail binary: the env replays a C++ rollout (a recorded demo) of
the same seed and actions exactly, compute_reward equals the step reward, expert success matches
`cfgail demos`, a policy loaded from a tiny run acts as `cfgail eval` did, datasets round-trip,
and bad input raises ValueError with a clear message.

usage: module_test.py CFGAIL_BINARY   (with PYTHONPATH=build/python)
"""
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import unittest

import numpy as np

import cfgail

BINARY = None
EVAL_SEED = 1000003  # `cfgail eval`'s default seed


def run_cli(*args):
    """Runs `cfgail args...`, failing the test on a non-zero exit; returns stdout."""
    r = subprocess.run([BINARY, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"cfgail {' '.join(args)}: exit {r.returncode}\n{r.stderr}")
    return r.stdout


class ModuleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="cfgail_python_test_")
        # expert demos from the command line, 3 episodes of each task below
        cls.demos = {}
        for task in ("FetchPush", "FetchSlide"):
            out = os.path.join(cls.tmp, task)
            cls.demos[task] = json.loads(run_cli("demos", "--env", task, "--episodes", "3",
                                                 "--seed", "5", "--out", out, "--json"))
            cls.demos[task]["dir"] = out
        # a tiny trained run, for the policy tests
        cls.run_dir = os.path.join(cls.tmp, "run")
        run_cli("train", "--env", "FetchReach", "--method", "goalgail", "--epochs", "1", "--seed", "3",
                "--quiet", "--run", cls.run_dir, "--set", "cycles=2", "--set", "updates_per_cycle=2",
                "--set", "batch_size=16", "--set", "test_episodes=2", "--set", "num_demos=2",
                "--set", "reward_samples=8")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_env_replays_a_cpp_rollout_exactly(self):
        data = cfgail.read_dataset(self.demos["FetchPush"]["dir"], env="FetchPush")
        self.assertEqual(data["info"]["env_name"], "FetchPush")
        env = cfgail.make("FetchPush")
        for ep in data["episodes"]:
            obs, info = env.reset(seed=ep["seed"])
            self.assertEqual(info, {})
            recorded = ep["observations"]
            for key in ("observation", "achieved_goal", "desired_goal"):
                self.assertEqual(obs[key].dtype, np.float64)
                np.testing.assert_array_equal(obs[key], recorded[key][0])
            for t, action in enumerate(ep["actions"]):
                obs, reward, terminated, truncated, info = env.step(action)
                for key in ("observation", "achieved_goal", "desired_goal"):
                    np.testing.assert_array_equal(obs[key], recorded[key][t + 1], err_msg=f"{key} t={t}")
                self.assertEqual(reward, ep["rewards"][t])
                self.assertFalse(terminated)
                self.assertEqual(truncated, t == len(ep["actions"]) - 1)
                self.assertEqual(info["is_success"], float(ep["infos"]["success"][t + 1]))

    def test_compute_reward_equals_the_step_reward(self):
        env = cfgail.make("FetchPush")
        rng = np.random.default_rng(0)
        obs, _ = env.reset(seed=2)
        achieved, desired, rewards = [], [], []
        for _ in range(env.max_episode_steps):
            obs, reward, _, _, info = env.step(rng.uniform(-1, 1, 4))
            self.assertEqual(env.compute_reward(obs["achieved_goal"], obs["desired_goal"], info), reward)
            achieved.append(obs["achieved_goal"])
            desired.append(obs["desired_goal"])
            rewards.append(reward)
        # batched, over any leading axes; a goal set on the achieved goal is a success
        batch = env.compute_reward(np.array(achieved), np.array(desired), None)
        np.testing.assert_array_equal(batch, rewards)
        self.assertEqual(batch.shape, (env.max_episode_steps,))
        grid = np.array(achieved).reshape(5, 10, 3)
        self.assertEqual(env.compute_reward(grid, grid, None).shape, (5, 10))
        self.assertTrue(np.all(env.compute_reward(grid, grid, None) == 0.0))

    def test_spaces_have_gymnasiums_fields(self):
        env = cfgail.make("FetchPush")
        space = env.observation_space
        self.assertEqual(set(space.spaces), {"observation", "achieved_goal", "desired_goal"})
        self.assertEqual(space["observation"].shape, (25,))
        self.assertEqual(space["desired_goal"].shape, (3,))
        self.assertEqual(space["observation"].dtype, np.float64)
        self.assertTrue(np.all(np.isinf(space["observation"].low)))
        self.assertEqual(env.action_space.shape, (4,))
        np.testing.assert_array_equal(env.action_space.low, -np.ones(4))
        np.testing.assert_array_equal(env.action_space.high, np.ones(4))
        self.assertEqual(env.spec.max_episode_steps, 50)
        obs, _ = env.reset(seed=0)
        self.assertTrue(space.contains(obs))
        self.assertTrue(env.action_space.contains(env.action_space.sample()))
        self.assertEqual(cfgail.make("FetchReach").observation_space["observation"].shape, (10,))

    def test_expert_success_matches_cfgail_demos(self):
        for task, demos in self.demos.items():
            env = cfgail.make(task)
            expert = cfgail.expert(env)
            successes = 0
            for i in range(demos["episodes"]):
                obs, _ = env.reset(seed=cfgail.split_seed(5, i))
                expert.reset()
                for _ in range(env.max_episode_steps):
                    obs, _, _, _, info = env.step(expert.act(obs))
                successes += info["is_success"]
            self.assertEqual(successes / demos["episodes"], demos["success_rate"], task)
        # the stateless rule acts on any obs
        env = cfgail.make("FetchPush")
        obs, _ = env.reset(seed=1)
        action = cfgail.expert("FetchPush").act(obs)
        self.assertEqual(action.shape, (4,))
        np.testing.assert_array_equal(action, cfgail.expert(env).act(obs))

    def test_dataset_round_trip(self):
        data = cfgail.read_dataset(self.demos["FetchPush"]["dir"])
        out = os.path.join(self.tmp, "copy")
        cfgail.write_dataset(out, data["episodes"], env="FetchPush", algorithm_name="copied")
        again = cfgail.read_dataset(out, env="FetchPush")
        self.assertEqual(again["info"]["algorithm_name"], "copied")
        for a, b in zip(data["episodes"], again["episodes"]):
            np.testing.assert_array_equal(a["actions"], b["actions"])
            np.testing.assert_array_equal(a["observations"]["observation"], b["observations"]["observation"])
            np.testing.assert_array_equal(a["infos"]["success"], b["infos"]["success"])
            self.assertEqual(a["seed"], b["seed"])
        summary = json.loads(run_cli("inspect", out, "--json"))
        self.assertEqual(summary["episodes"], 3)
        with self.assertRaisesRegex(ValueError, "a dataset exists already"):
            cfgail.write_dataset(out, data["episodes"], env="FetchPush")
        broken = dict(data["episodes"][0], actions=data["episodes"][0]["actions"][:, :3])
        with self.assertRaisesRegex(ValueError, r"episodes\[0\]\['actions'\]: expected shape \(n, 4\), got \(50, 3\)"):
            cfgail.write_dataset(os.path.join(self.tmp, "broken"), [broken], env="FetchPush")
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "broken")))
        # flags are 0 or 1: 256 is not False, 0.5 not a flag, 257 not True
        first = data["episodes"][0]
        for key, value, shown in (("terminations", 256, "256.0"), ("truncations", 0.5, "0.5")):
            flags = np.zeros(50)
            flags[3] = value
            with self.assertRaisesRegex(ValueError, rf"episodes\[0\]\['{key}'\]\[3\] is {shown}: "
                                                    r"expected 0 or 1 \(False or True\)"):
                cfgail.write_dataset(os.path.join(self.tmp, "broken"), [dict(first, **{key: flags})],
                                     env="FetchPush")
        success = np.zeros(51)
        success[0] = 257
        with self.assertRaisesRegex(ValueError, r"\['infos'\]\['success'\]\[0\] is 257.0"):
            cfgail.write_dataset(os.path.join(self.tmp, "broken"),
                                 [dict(first, infos={"success": success})], env="FetchPush")
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "broken")))

    def test_policy_acts_as_cfgail_eval(self):
        run = self.run_dir
        result = json.loads(run_cli("eval", run, "--episodes", "3", "--rewards", "--json"))
        with open(os.path.join(run, "eval_rewards.csv")) as f:
            rows = list(csv.DictReader(f))
        policy = cfgail.load_policy(run)
        self.assertEqual((policy.env, policy.method, policy.epoch), ("FetchReach", "goalgail", 1))
        env = cfgail.make("FetchReach")
        successes = 0
        for i in range(3):
            obs, _ = env.reset(seed=cfgail.split_seed(EVAL_SEED, i))
            policy.reset()
            for t in range(env.max_episode_steps):
                action = policy.act(obs)
                row = rows[i * env.max_episode_steps + t]
                # eval_rewards.csv keeps 6 significant digits
                np.testing.assert_allclose(action, [float(row[f"a{k}"]) for k in range(4)],
                                           rtol=1e-5, atol=1e-6, err_msg=f"episode {i} t={t}")
                obs, _, _, _, info = env.step(action)
            successes += info["is_success"]
        self.assertEqual(successes / 3, result["success_rate"])
        # readers share the run: a second policy of it acts alike; a writer (eval) waits for both
        obs, _ = env.reset(seed=7)
        second = cfgail.load_policy(run)
        np.testing.assert_array_equal(second.act(obs), policy.act(obs))
        with self.assertRaisesRegex(AssertionError, "in use by another process"):
            run_cli("eval", run, "--episodes", "1")
        del policy, second
        with self.assertRaisesRegex(ValueError, "not a cfgail run"):
            cfgail.load_policy(self.tmp)

    def test_state_dict_computes_what_act_computes(self):
        # a numpy forward of state_dict() gives act()'s actions: goalgail's pi(s, g), and
        # cf-goalgail's pi(s, g, m) and pi(m) with m = e_m(s, g, mu_u*)
        def normalise(x, mean, std, c):
            x = np.clip(x, -c["clip_raw"], c["clip_raw"])
            return np.clip((x - mean) / np.maximum(std, c["eps"]), -c["clip_range"], c["clip_range"])

        def mlp(x, state, prefix):
            layers = sorted({int(k[len(prefix):].split(".")[0]) for k in state if k.startswith(prefix)})
            for i, layer in enumerate(layers):
                x = x @ state[f"{prefix}{layer}.weight"].T + state[f"{prefix}{layer}.bias"]
                x = np.maximum(x, 0) if i + 1 < len(layers) else x
            return x

        def numpy_act(policy, obs):
            state, c = policy.state_dict(), policy.config
            s = normalise(obs["observation"], state["obs_norm.mean"], state["obs_norm.std"],
                          c["normaliser"])
            g = normalise(obs["desired_goal"], state["goal_norm.mean"], state["goal_norm.std"],
                          c["normaliser"])
            x = np.concatenate([s, g]).astype(np.float32)
            if policy.method == "cf-goalgail":
                m_dim = c["scm"]["m_dim"]
                m = mlp(np.concatenate([x, state["scm.mu_u_star"]]), state, "scm.m_encoder.")[:m_dim]
                x = m if c["policy_input"] == "motivator" else np.concatenate([x, m])
            return np.tanh(mlp(x, state, "actor."))

        small = ["--epochs", "1", "--seed", "4", "--quiet", "--set", "cycles=2",
                 "--set", "updates_per_cycle=2", "--set", "batch_size=16", "--set", "test_episodes=1",
                 "--set", "num_demos=2", "--set", "reward_samples=8", "--set",
                 "scm.pretrain_iterations=5", "--demos", self.demos["FetchPush"]["dir"]]
        runs = [self.run_dir]
        for name, extra in (("cf_sgm", []), ("cf_m", ["--set", "policy_input=motivator"])):
            runs.append(os.path.join(self.tmp, name))
            run_cli("train", "--env", "FetchPush", "--method", "cf-goalgail", "--run", runs[-1],
                    *small, *extra)
        for run in runs:
            policy = cfgail.load_policy(run)
            state = policy.state_dict()
            self.assertEqual(state["actor.0.weight"].dtype, np.float32)
            self.assertEqual(state["obs_norm.mean"].dtype, np.float64)
            env = cfgail.make(policy.env)
            obs, _ = env.reset(seed=9)
            for t in range(5):
                np.testing.assert_allclose(numpy_act(policy, obs), policy.act(obs), rtol=1e-4,
                                           atol=1e-5, err_msg=f"{run} t={t}")
                obs, *_ = env.step(policy.act(obs))
            # a copy: changing it changes nothing of the policy
            state["actor.0.weight"][:] = 0
            self.assertTrue(policy.state_dict()["actor.0.weight"].any())
            del policy

    def test_state_dict_loads_into_torch(self):
        # the actor's arrays load, strictly, into the torch.nn.Sequential they name (Debian's
        # python3-torch), which then gives act()'s actions on normalised (s, g)
        import torch

        policy = cfgail.load_policy(self.run_dir)
        state, norm = policy.state_dict(), policy.config["normaliser"]
        actor_state = {k[len("actor."):]: torch.from_numpy(v) for k, v in state.items()
                       if k.startswith("actor.")}
        widths = [actor_state[f"{i}.weight"].shape for i in range(0, 2 * len(actor_state), 2)
                  if f"{i}.weight" in actor_state]
        layers = []
        for i, (out_dim, in_dim) in enumerate(widths):
            layers.append(torch.nn.Linear(in_dim, out_dim))
            layers.append(torch.nn.ReLU() if i + 1 < len(widths) else torch.nn.Tanh())
        actor = torch.nn.Sequential(*layers)
        actor.load_state_dict(actor_state)  # strict: every name and shape as torch's own

        def normalise(x, key):
            x = np.clip(x, -norm["clip_raw"], norm["clip_raw"])
            x = (x - state[f"{key}.mean"]) / np.maximum(state[f"{key}.std"], norm["eps"])
            return np.clip(x, -norm["clip_range"], norm["clip_range"])

        env = cfgail.make(policy.env)
        obs, _ = env.reset(seed=21)
        for t in range(5):
            x = np.concatenate([normalise(obs["observation"], "obs_norm"),
                                normalise(obs["desired_goal"], "goal_norm")]).astype(np.float32)
            with torch.no_grad():
                ours = actor(torch.from_numpy(x)).numpy()
            np.testing.assert_allclose(ours, policy.act(obs), rtol=1e-4, atol=1e-5,
                                       err_msg=f"t={t}")
            obs, *_ = env.step(policy.act(obs))
        del policy

    def test_torch_and_cfgail_in_one_process_either_order(self):
        # Debian's python3-torch and cfgail link the same LibTorch: imported in either order, a
        # loaded policy acts as in a process without torch, and torch still computes
        script = """
import sys, numpy as np
first, second = sys.argv[1:3]
mods = {m: __import__(m) for m in (first, second)}
cfgail, torch = mods["cfgail"], mods["torch"]
policy = cfgail.load_policy(sys.argv[3])
obs, _ = cfgail.make(policy.env).reset(seed=21)
print(" ".join(repr(float(a)) for a in policy.act(obs)))
assert float(torch.ones(3).sum()) == 3.0
"""
        plain = cfgail.load_policy(self.run_dir)
        obs, _ = cfgail.make(plain.env).reset(seed=21)
        expected = " ".join(repr(float(a)) for a in plain.act(obs))
        del plain
        for order in (("torch", "cfgail"), ("cfgail", "torch")):
            r = subprocess.run([sys.executable, "-c", script, *order, self.run_dir],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, f"{order}: {r.stderr}")
            self.assertEqual(r.stdout.strip(), expected, order)

    def test_policy_of_a_run_on_read_only_storage(self):
        # a read-only bind mount of a copy of the run (root only), without its .lock file too
        copy, mounted = os.path.join(self.tmp, "ro_copy"), os.path.join(self.tmp, "ro_mounted")
        shutil.copytree(self.run_dir, copy, ignore=shutil.ignore_patterns(".lock"))
        os.makedirs(mounted)
        made = subprocess.run(f"mount --bind {copy} {mounted} && mount -o remount,bind,ro {mounted}",
                              shell=True, capture_output=True)
        if made.returncode != 0:
            subprocess.run(["umount", mounted], capture_output=True)
            self.skipTest("cannot make a read-only bind mount here (needs root)")
        try:
            policy = cfgail.load_policy(mounted)
            obs, _ = cfgail.make("FetchReach").reset(seed=3)
            self.assertEqual(policy.act(obs).shape, (4,))
            del policy
        finally:
            subprocess.run(["umount", mounted], check=True)
        self.assertNotIn(".lock", os.listdir(copy))

    def test_bad_input_raises_value_error(self):
        with self.assertRaisesRegex(ValueError, "FetchJump.*FetchReach"):
            cfgail.make("FetchJump")
        with self.assertRaisesRegex(ValueError, "FetchJump"):
            cfgail.expert("FetchJump")
        env = cfgail.make("FetchPush")
        obs, _ = env.reset(seed=0)
        with self.assertRaisesRegex(ValueError, r"action: expected shape \(4,\), got \(3,\)"):
            env.step(np.zeros(3))
        with self.assertRaisesRegex(ValueError, r"action: expected shape \(4,\), got \(2, 4\)"):
            env.step(np.zeros((2, 4)))
        with self.assertRaisesRegex(ValueError, r"action\[2\] is nan: expected finite values"):
            env.step(np.array([0.0, 0.0, np.nan, 0.0]))
        with self.assertRaisesRegex(ValueError, "action: expected an array of numbers"):
            env.step("up")
        with self.assertRaisesRegex(ValueError, r"seed: expected an integer from 0 to 2\*\*64 - 1"):
            env.reset(seed=-1)
        with self.assertRaisesRegex(ValueError, r"compute_reward: achieved_goal holds nan: "
                                                r"expected finite values"):
            env.compute_reward(np.array([np.nan, 0.0, 0.0]), np.zeros(3), None)
        with self.assertRaisesRegex(ValueError, r"differ in shape"):
            env.compute_reward(np.zeros((2, 3)), np.zeros((3, 3)), None)
        with self.assertRaisesRegex(ValueError, r"obs\['observation'\]: expected shape \(25,\), got \(10,\)"):
            cfgail.expert("FetchPush").act(dict(obs, observation=np.zeros(10)))
        with self.assertRaisesRegex(ValueError, "missing key 'desired_goal'"):
            cfgail.expert("FetchPush").act({"observation": obs["observation"],
                                            "achieved_goal": obs["achieved_goal"]})
        with self.assertRaisesRegex(ValueError, "missing"):
            cfgail.read_dataset(os.path.join(self.tmp, "nothing"))
        # the env is still usable after refused input
        env.step(np.zeros(4))

    def test_threads_step_their_own_envs(self):
        # the GIL is released inside step: two threads stepping their own envs at once end where
        # one alone does
        def rollout(out):
            env = cfgail.make("FetchPush")
            obs, _ = env.reset(seed=4)
            for _ in range(50):
                obs, *_ = env.step(np.array([0.5, -0.5, 0.1, 0.0]))
            out.append(obs["observation"])
        alone, together = [], []
        rollout(alone)
        threads = [threading.Thread(target=rollout, args=(together,)) for _ in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for obs in together:
            np.testing.assert_array_equal(obs, alone[0])

    def test_threads_sharing_an_env_take_turns(self):
        # four threads stepping and resetting one env (in a child, so that a crash fails this test
        # alone): each call takes its turn on the env, none crashes MuJoCo
        script = """
import threading, numpy as np, cfgail
env = cfgail.make("FetchPush")
bad = []
def work(i):
    rng = np.random.default_rng(i)
    for k in range(2000):
        if k % 50 == 0:
            env.reset(seed=i)
        obs, reward, *_ = env.step(rng.uniform(-1, 1, 4))
        if not (np.isfinite(obs["observation"]).all() and reward in (0.0, -1.0)):
            bad.append(k)
threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
for t in threads: t.start()
for t in threads: t.join()
print(len(bad))
"""
        r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, f"four threads on one env: exit {r.returncode}\n{r.stderr}")
        self.assertEqual(r.stdout.strip(), "0")

    def test_threads_sharing_a_policy_act_as_one_thread(self):
        # four threads acting on one policy, each on its own observations, get exactly the
        # actions one thread gets (the policy's action cache is used by one thread at a time)
        policy = cfgail.load_policy(self.run_dir)
        env = cfgail.make("FetchReach")
        rng = np.random.default_rng(0)
        base, _ = env.reset(seed=0)
        inputs = [[{k: v + rng.normal(0, 0.1, v.shape) for k, v in base.items()} for _ in range(500)]
                  for _ in range(4)]
        alone = [[policy.act(obs) for obs in mine] for mine in inputs]
        together = [None] * 4
        def work(i):
            together[i] = [policy.act(obs) for obs in inputs[i] for _ in range(4)][::4]
        threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for i in range(4):
            np.testing.assert_array_equal(np.array(together[i]), np.array(alone[i]), f"thread {i}")


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
