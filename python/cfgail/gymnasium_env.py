"""cfgail's Fetch tasks as Gymnasium envs, registered on `import cfgail` where Gymnasium is
installed: gymnasium.make("cfgail/FetchPush-v0") (and FetchReach, FetchPickAndPlace, FetchSlide)
gives a gymnasium.Env with real gymnasium.spaces (a Dict of float64 Box observations, a float32
Box [-1, 1]^4 action), the GoalEnv API (compute_reward, compute_terminated, compute_truncated)
Gymnasium's TimeLimit at the task's 50 steps and render_mode="rgb_array" (offscreen, headless
EGL), so that its wrappers, env checker and vector envs take it as they take
Gymnasium-Robotics' own.
"""
import gymnasium
import numpy as np
from gymnasium import spaces

from . import make

TASKS = ("FetchReach", "FetchPush", "FetchPickAndPlace", "FetchSlide")


class FetchEnv(gymnasium.Env):
    """One cfgail Fetch task behind gymnasium.Env. reset(seed=S) resets the task from S;
    reset() without a seed draws the task's seed from the env's np_random, so that a seeded
    env gives the same episodes again. render_mode="rgb_array": render() returns the current
    state as uint8 [height, width, 3], drawn as Gymnasium-Robotics draws it (its camera, the
    goal a red sphere; 480 x 480 as there by default)."""

    # a Fetch step is 20 MuJoCo steps of 2 ms: 25 steps a second, as Gymnasium-Robotics says
    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(self, task, render_mode=None, width=480, height=480):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r}: expected None or one of "
                             f"{self.metadata['render_modes']}")
        self.render_mode = render_mode
        self._size = (width, height)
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

    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn("render() without a render_mode: make the env with "
                                  "render_mode=\"rgb_array\"")
            return None
        return self._env.render(*self._size)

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
