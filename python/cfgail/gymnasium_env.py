"""cfgail's Fetch tasks as Gymnasium envs, registered on `import cfgail` where Gymnasium is
installed: gymnasium.make("cfgail/FetchPush-v0") (and FetchReach, FetchPickAndPlace, FetchSlide)
gives a gymnasium.Env with real gymnasium.spaces (a Dict of float64 Box observations, a float32
Box [-1, 1]^4 action), the GoalEnv API (compute_reward, compute_terminated, compute_truncated)
and Gymnasium's TimeLimit at the task's 50 steps, so that its wrappers, env checker and vector
envs take it as they take Gymnasium-Robotics' own.
"""
import gymnasium
import numpy as np
from gymnasium import spaces

from . import make

TASKS = ("FetchReach", "FetchPush", "FetchPickAndPlace", "FetchSlide")


class FetchEnv(gymnasium.Env):
    """One cfgail Fetch task behind gymnasium.Env. reset(seed=S) resets the task from S;
    reset() without a seed draws the task's seed from the env's np_random, so that a seeded
    env gives the same episodes again. No render modes yet (cfgail render draws videos)."""

    metadata = {"render_modes": []}

    def __init__(self, task):
        self._env = make(task)
        box = lambda n: spaces.Box(-np.inf, np.inf, (n,), np.float64)
        self.observation_space = spaces.Dict({
            "observation": box(self._env.obs_dim),
            "achieved_goal": box(self._env.goal_dim),
            "desired_goal": box(self._env.goal_dim),
        })
        self.action_space = spaces.Box(-1.0, 1.0, (self._env.action_dim,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        task_seed = seed if seed is not None else int(self.np_random.integers(2**63))
        return self._env.reset(seed=task_seed)

    def step(self, action):
        return self._env.step(np.asarray(action, dtype=np.float64))

    def compute_reward(self, achieved_goal, desired_goal, info):
        return self._env.compute_reward(achieved_goal, desired_goal, info)

    # the GoalEnv API of Gymnasium-Robotics: a Fetch episode ends by its time limit only
    def compute_terminated(self, achieved_goal, desired_goal, info):
        return False

    def compute_truncated(self, achieved_goal, desired_goal, info):
        return False


def register():
    """Registers cfgail/<task>-v0 for each task (once)."""
    for task in TASKS:
        env_id = f"cfgail/{task}-v0"
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point="cfgail.gymnasium_env:FetchEnv",
                               kwargs={"task": task},
                               max_episode_steps=make(task).max_episode_steps)
