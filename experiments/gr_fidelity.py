#!/usr/bin/env python3
"""cfgail's Fetch tasks against Gymnasium-Robotics' own (FetchReach-v4 etc., PyPI's MuJoCo), per
task over the same seeded episodes:
- success: the stateless scripted expert of the task (cfgail.expert(name), which acts on the
  observation alone: for FetchSlide the plain striker) acting on each env, 50 steps an episode;
- reset distributions: the object's position (observation[3:6]) and the goal after --resets
  seeded resets, mean and range on each env;
- compute_reward: cfgail's and GR's on the same (achieved, desired) pairs: each achieved goal of
  both envs' episodes against its episode's goal, the episode before's, and a point near it (up
  to 0.06 away per coordinate, around the 0.05 success distance).

usage: PYTHONPATH=build/python .venv/bin/python experiments/gr_fidelity.py [--episodes 100]
       [--resets 1000] [--json out.json]
"""
import argparse
import json

import gymnasium
import gymnasium_robotics
import numpy as np

import cfgail

GR_ID = {"FetchReach": "FetchReach-v4", "FetchPush": "FetchPush-v4",
         "FetchPickAndPlace": "FetchPickAndPlace-v4", "FetchSlide": "FetchSlide-v4"}


def rollouts(env, expert, episodes, steps):
    """Seeded expert episodes: success of each, every achieved goal [episodes * steps, 3] and the
    episode's desired goal for each of them."""
    success, achieved, desired = [], [], []
    for seed in range(episodes):
        obs, _ = env.reset(seed=seed)
        info = {}
        for _ in range(steps):
            obs, _, _, _, info = env.step(expert.act(obs))
            achieved.append(obs["achieved_goal"])
            desired.append(obs["desired_goal"])
        success.append(float(info["is_success"]))
    return np.array(success), np.array(achieved), np.array(desired)


def spread(values):
    """Mean, min and max per coordinate of [n, 3] values, rounded for the table."""
    return {"mean": np.round(values.mean(0), 4).tolist(), "min": np.round(values.min(0), 4).tolist(),
            "max": np.round(values.max(0), 4).tolist()}


def compare_task(task, episodes, resets):
    """One task's row: success, reset spreads and compute_reward agreement on both envs."""
    ours = cfgail.make(task)
    theirs = gymnasium.make(GR_ID[task]).unwrapped
    expert = cfgail.expert(task)
    steps = ours.max_episode_steps
    row = {"task": task, "gr_env": GR_ID[task], "episodes": episodes, "resets": resets}
    runs = {}
    for name, env in (("cfgail", ours), ("gr", theirs)):
        success, achieved, desired = rollouts(env, expert, episodes, steps)
        runs[name] = (achieved, desired)
        row[f"{name}_success"] = float(success.mean())
        firsts = [env.reset(seed=seed)[0] for seed in range(resets)]
        row[f"{name}_goal"] = spread(np.array([o["desired_goal"] for o in firsts]))
        if task != "FetchReach":
            row[f"{name}_object"] = spread(np.array([o["observation"][3:6] for o in firsts]))
    # the same pairs through both rewards: achieved goals against their own episode's goals,
    # against the episode before's, and against themselves moved by up to 0.06 per coordinate
    # (around the 0.05 success distance)
    reached = np.concatenate([runs["cfgail"][0], runs["gr"][0]])
    goals = np.concatenate([runs["cfgail"][1], runs["gr"][1]])
    nearby = reached + np.random.default_rng(0).uniform(-0.06, 0.06, reached.shape)
    achieved = np.concatenate([reached] * 3)
    desired = np.concatenate([goals, np.roll(goals, steps, 0), nearby])
    r_ours = ours.compute_reward(achieved, desired, {})
    r_theirs = theirs.compute_reward(achieved, desired, {})
    row["reward_pairs"] = len(achieved)
    row["reward_success_share"] = float((r_theirs == 0).mean())
    row["reward_disagreements"] = int((r_ours != r_theirs).sum())
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=100, help="seeded episodes per env and task")
    parser.add_argument("--resets", type=int, default=1000, help="seeded resets per env and task")
    parser.add_argument("--json", help="also write the rows to this file")
    args = parser.parse_args()
    gymnasium.register_envs(gymnasium_robotics)
    rows = [compare_task(task, args.episodes, args.resets) for task in cfgail.env_names()]
    print(f"{'task':<18} {'success cfgail':>14} {'success GR':>10} {'reward pairs':>12} "
          f"{'successes':>9} {'disagree':>8}")
    for r in rows:
        print(f"{r['task']:<18} {r['cfgail_success']:>14.2f} {r['gr_success']:>10.2f} "
              f"{r['reward_pairs']:>12} {r['reward_success_share']:>9.2f} "
              f"{r['reward_disagreements']:>8}")
    for r in rows:
        for what in ("goal", "object"):
            if f"cfgail_{what}" in r:
                print(f"{r['task']} {what} at reset: cfgail {r[f'cfgail_{what}']}, "
                      f"GR {r[f'gr_{what}']}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
