#!/usr/bin/env python3
"""A peer a user would pick instead of `cfgail train --method her`: Stable-Baselines3's DDPG with
its HerReplayBuffer on a Fetch task through Gymnasium, at our her run's settings where SB3 has
them (batch 256, actor and critic 3 x 256, lr 1e-3, gamma 0.98, polyak 0.95 as tau 0.05, HER
"future" with 4 sampled goals = relabel share 0.8, 40 gradient steps after every 2 episodes,
Gaussian action noise 0.2, a 1M-step buffer, one thread). What SB3 does not have: our
observation normaliser, the 0.3 share of random actions, the actions' L2 penalty and the clipped
targets. Every --eval-every env steps it tests the deterministic policy on --test-episodes
seeded episodes and writes a CSV row: env_steps, wall_s (training only, tests excluded),
wall_per_1000_steps, test_success.

The env is cfgail's (--env cfgail/FetchPush-v0, stepped in a subprocess by remote_env.py: PyPI's
torch and cfgail's LibTorch are two builds that cannot share a process) or Gymnasium-Robotics'
own (--env FetchPush-v4).

usage (the venv of experiments/peers/README.md):
  PYTHONPATH=build/python experiments/peers/.venv/bin/python experiments/peers/sb3_her.py \
      --env cfgail/FetchPush-v0 --steps 50000 --out runs/peers/sb3-cfgail-push.csv
"""
import argparse
import csv
import os
import time

import gymnasium
import numpy as np

# torch and SB3 are imported inside the functions that use them: the subprocess that steps
# cfgail's env imports this file too, and must not load PyPI's torch


def make_env(env_id):
    """A thunk for SB3's vector env: cfgail's env behind a RemoteEnv (its subprocess has no
    torch), Gymnasium-Robotics' in this process."""
    def thunk():
        if env_id.startswith("cfgail/"):
            from remote_env import RemoteEnv
            return RemoteEnv(env_id)
        import gymnasium_robotics
        gymnasium.register_envs(gymnasium_robotics)
        return gymnasium.make(env_id)
    return thunk


def vector_env(env_id):
    """SB3's one-env vector env around make_env's env."""
    from stable_baselines3.common.vec_env import DummyVecEnv
    return DummyVecEnv([make_env(env_id)])


def test_success(model, env, episodes, seed):
    """Share of `episodes` seeded deterministic episodes that end in success."""
    wins = 0
    for i in range(episodes):
        env.seed(seed + i)
        obs = env.reset()
        done, info = False, [{}]
        while not done:
            action, _ = model.predict(obs, deterministic=True)
            obs, _, dones, info = env.step(action)
            done = bool(dones[0])
        wins += float(info[0].get("is_success", 0.0))
    return wins / episodes


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--env", default="cfgail/FetchPush-v0", help="a Gymnasium id")
    parser.add_argument("--steps", type=int, default=50000, help="env steps to train")
    parser.add_argument("--eval-every", type=int, default=5000, help="env steps between tests")
    parser.add_argument("--test-episodes", type=int, default=10, help="episodes of each test")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", required=True, help="the CSV to write")
    args = parser.parse_args()
    import torch
    from stable_baselines3 import DDPG, HerReplayBuffer
    from stable_baselines3.common.noise import NormalActionNoise

    torch.set_num_threads(1)
    train_env, test_env = vector_env(args.env), vector_env(args.env)
    model = DDPG(
        "MultiInputPolicy", train_env, replay_buffer_class=HerReplayBuffer,
        replay_buffer_kwargs=dict(n_sampled_goal=4, goal_selection_strategy="future"),
        learning_rate=1e-3, buffer_size=1_000_000, learning_starts=100, batch_size=256,
        tau=0.05, gamma=0.98, train_freq=(2, "episode"), gradient_steps=40,
        action_noise=NormalActionNoise(np.zeros(4), 0.2 * np.ones(4)),
        policy_kwargs=dict(net_arch=[256, 256, 256]), seed=args.seed, device="cpu")
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(args.out, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["env_steps", "wall_s", "wall_per_1000_steps", "test_success"])
        wall = 0.0
        while model.num_timesteps < args.steps:
            start = time.perf_counter()
            model.learn(total_timesteps=args.eval_every, reset_num_timesteps=False)
            wall += time.perf_counter() - start
            success = test_success(model, test_env, args.test_episodes, 1_000_003)
            out.writerow([model.num_timesteps, round(wall, 2),
                          round(1000 * wall / model.num_timesteps, 3), success])
            f.flush()
            print(f"{args.env}: {model.num_timesteps} steps, {wall:.0f} s, success {success:.2f}",
                  flush=True)
    train_env.close()
    test_env.close()


if __name__ == "__main__":
    main()
