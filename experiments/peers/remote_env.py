"""A Gymnasium env that lives in a forkserver subprocess: for cfgail's envs beside PyPI's torch,
which cannot share a process with cfgail's LibTorch (docs/python.md). The proxy forwards reset,
step, compute_reward and close, and has the env's spaces and spec; nothing here imports torch.
"""
import multiprocessing

import gymnasium


def _serve(env_id, pipe):
    """The subprocess: makes the env and answers (method, args, kwargs) until "close"."""
    import cfgail  # noqa: F401 (registers cfgail/Fetch*-v0)

    env = gymnasium.make(env_id)
    pipe.send((env.observation_space, env.action_space, env.spec))
    while True:
        try:
            method, args, kwargs = pipe.recv()
        except EOFError:  # the parent went away without close()
            return
        if method == "close":
            env.close()
            pipe.send(None)
            return
        target = env.unwrapped if method == "compute_reward" else env
        pipe.send(getattr(target, method)(*args, **kwargs))


class RemoteEnv(gymnasium.Env):
    """gymnasium.make(env_id), stepped in a subprocess."""

    metadata = {"render_modes": []}

    def __init__(self, env_id):
        context = multiprocessing.get_context("forkserver")
        self._pipe, child = context.Pipe()
        self._process = context.Process(target=_serve, args=(env_id, child), daemon=True)
        self._process.start()
        self.observation_space, self.action_space, self.spec = self._pipe.recv()

    def _call(self, method, *args, **kwargs):
        self._pipe.send((method, args, kwargs))
        return self._pipe.recv()

    def reset(self, *, seed=None, options=None):
        return self._call("reset", seed=seed, options=options)

    def step(self, action):
        return self._call("step", action)

    def compute_reward(self, achieved_goal, desired_goal, info):
        return self._call("compute_reward", achieved_goal, desired_goal, info)

    def close(self):
        if self._process.is_alive():
            self._call("close")
            self._process.join()
