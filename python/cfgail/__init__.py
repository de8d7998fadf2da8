"""cfgail from Python: the Fetch tasks with Gymnasium's GoalEnv API, the scripted experts,
Minari-layout datasets and trained policies of cfgail run directories.

    import cfgail
    env = cfgail.make("FetchPush")
    obs, info = env.reset(seed=0)
    expert = cfgail.expert(env)
    obs, reward, terminated, truncated, info = env.step(expert.act(obs))

make()'s spaces are duck-typed Box and Dict with Gymnasium's fields (shape, low, high, dtype;
spaces), so that cfgail needs no Gymnasium. Where Gymnasium is installed, importing cfgail
registers gymnasium.make("cfgail/FetchPush-v0") and the other tasks, with real gymnasium.spaces
(cfgail/gymnasium_env.py). Bad input (a task name, an action's shape, a NaN) raises ValueError.
"""
import numpy as np

from . import _cfgail
from ._cfgail import Error, env_names, expert, load_policy, read_dataset, split_seed, write_dataset

__all__ = ["Box", "Dict", "Env", "Error", "env_names", "expert", "load_policy", "make",
           "read_dataset", "split_seed", "write_dataset"]


class Box:
    """A box in R^n, as gymnasium.spaces.Box: shape, low, high, dtype."""

    def __init__(self, low, high, shape, dtype=np.float64):
        self.dtype = np.dtype(dtype)
        self.shape = tuple(shape)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)
        self._rng = np.random.default_rng()

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        """Uniform in a bounded box, normal where a bound is infinite."""
        bounded = np.isfinite(self.low) & np.isfinite(self.high)
        low = np.where(bounded, self.low, 0.0)
        high = np.where(bounded, self.high, 1.0)
        out = np.where(bounded, self._rng.uniform(low, high), self._rng.normal(size=self.shape))
        return out.astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class Dict:
    """A dict of spaces, as gymnasium.spaces.Dict: spaces, [key], keys()."""

    def __init__(self, spaces):
        self.spaces = dict(spaces)
        self.shape = None
        self.dtype = None

    def __getitem__(self, key):
        return self.spaces[key]

    def keys(self):
        return self.spaces.keys()

    def seed(self, seed=None):
        return [s.seed(None if seed is None else seed + i) for i, s in enumerate(self.spaces.values())]

    def sample(self):
        return {k: s.sample() for k, s in self.spaces.items()}

    def contains(self, x):
        return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(
            self.spaces[k].contains(v) for k, v in x.items())

    __contains__ = contains

    def __repr__(self):
        return "Dict(" + ", ".join(f"{k!r}: {s}" for k, s in self.spaces.items()) + ")"


class Spec:
    """The env spec fields Gymnasium code reads: id and max_episode_steps."""

    def __init__(self, env_id, max_episode_steps):
        self.id = env_id
        self.max_episode_steps = max_episode_steps


class Env(_cfgail.Env):
    """A Fetch task (GoalEnv): reset(seed=None, options=None) -> (obs, info); step(action) ->
    (obs, reward, terminated, truncated, info); compute_reward(achieved_goal, desired_goal, info)
    vectorised over leading axes; observation_space (Dict of Box, float64) and action_space
    (Box [-1, 1]^4, float32, as Gymnasium-Robotics declares it)."""

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, name):
        super().__init__(name)
        self.observation_space = Dict({
            "observation": Box(-np.inf, np.inf, (self.obs_dim,)),
            "achieved_goal": Box(-np.inf, np.inf, (self.goal_dim,)),
            "desired_goal": Box(-np.inf, np.inf, (self.goal_dim,)),
        })
        self.action_space = Box(-1.0, 1.0, (self.action_dim,), np.float32)
        self.spec = Spec(self.name + "-v4", self.max_episode_steps)

    @property
    def unwrapped(self):
        return self

    def close(self):
        pass


def make(name):
    """The task `name` (one of env_names()) as an Env; ValueError for another name."""
    return Env(name)


# with Gymnasium installed: gymnasium.make("cfgail/FetchPush-v0") and the other tasks
try:
    import gymnasium as _gymnasium  # noqa: F401
except ImportError:
    pass
else:
    from . import gymnasium_env as _gymnasium_env
    _gymnasium_env.register()
