"""Env steps/s through the Python module beside `cfgail bench env`'s C++ figure, per task, with
the scripted expert acting, and, where Gymnasium-Robotics is installed (as in .venv/), the same
for its own Fetch env (FetchPush-v4 etc., unwrapped: the env alone, as cfgail.make's). The Python
envs both take the stateless expert of the task (cfgail.expert(name); for FetchSlide the plain
striker), so they step on the same rule; the C++ bench runs the task's expert. As in the C++
bench, only step() is timed (reset and the expert's act are not); each rate is the median of
--repeats measurements of --seconds / --repeats seconds.

usage: PYTHONPATH=build/python .venv/bin/python bench/python_env_bench.py build/apps/cfgail/cfgail
       [--seconds 3] [--repeats 3]
"""
import argparse
import json
import statistics
import subprocess
import time

import cfgail

STEPS = 50  # a Fetch episode
GR_ID = {"FetchReach": "FetchReach-v4", "FetchPush": "FetchPush-v4",
         "FetchPickAndPlace": "FetchPickAndPlace-v4", "FetchSlide": "FetchSlide-v4"}


def python_rate(env, expert, seconds, repeats):
    """Median env steps/s of env.step called from Python, episodes of STEPS steps."""
    rates, seed = [], 0
    for _ in range(repeats):
        steps, stepping = 0, 0.0
        start = time.perf_counter()
        while steps == 0 or time.perf_counter() - start < seconds / repeats:
            obs, _ = env.reset(seed=seed)
            expert.reset()
            seed += 1
            for _ in range(STEPS):
                action = expert.act(obs)
                t0 = time.perf_counter()
                obs, *_ = env.step(action)
                stepping += time.perf_counter() - t0
                steps += 1
        rates.append(steps / stepping)
    return statistics.median(rates)


def gymnasium_robotics_env(task):
    """Gymnasium-Robotics' own env of the task, unwrapped; None when it is not installed."""
    try:
        import gymnasium
        import gymnasium_robotics
    except ImportError:
        return None
    gymnasium.register_envs(gymnasium_robotics)
    return gymnasium.make(GR_ID[task]).unwrapped


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("cfgail", help="the cfgail binary, for `cfgail bench env --json`")
    parser.add_argument("--seconds", type=float, default=3.0, help="measuring time per task")
    parser.add_argument("--repeats", type=int, default=3, help="measurements per task (median)")
    args = parser.parse_args()
    native = json.loads(subprocess.run(
        [args.cfgail, "bench", "env", "--json", "--seconds", str(args.seconds),
         "--repeats", str(args.repeats)], check=True, capture_output=True, text=True).stdout)
    print(f"{'task':<18} {'C++ steps/s':>12} {'python steps/s':>15} {'GR steps/s':>11} "
          f"{'python/C++':>11} {'GR/python':>10}")
    for task in cfgail.env_names():
        cpp = native["tasks"][task]["env_steps_per_s"]
        py = python_rate(cfgail.make(task), cfgail.expert(task), args.seconds, args.repeats)
        gr_env = gymnasium_robotics_env(task)
        gr = python_rate(gr_env, cfgail.expert(task), args.seconds, args.repeats) if gr_env else None
        gr_cols = f"{gr:>11.0f} {py / cpp:>11.2f} {gr / py:>10.2f}" if gr else \
            f"{'-':>11} {py / cpp:>11.2f} {'-':>10}"
        print(f"{task:<18} {cpp:>12.0f} {py:>15.0f} {gr_cols}")


if __name__ == "__main__":
    main()
