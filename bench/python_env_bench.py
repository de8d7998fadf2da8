"""Env steps/s through the Python module beside `cfgail bench env`'s C++ figure, per task, with
the scripted expert acting. As in the C++ bench, only step() is timed (reset and the expert's act
are not); each rate is the median of --repeats measurements of --seconds / --repeats seconds.

usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_env_bench.py build/apps/cfgail/cfgail
       [--seconds 3] [--repeats 3]
"""
import argparse
import json
import statistics
import subprocess
import time

import cfgail


def python_rate(task, seconds, repeats):
    """Median env steps/s of env.step called from Python."""
    env = cfgail.make(task)
    expert = cfgail.expert(env)
    rates, seed = [], 0
    for _ in range(repeats):
        steps, stepping = 0, 0.0
        start = time.perf_counter()
        while steps == 0 or time.perf_counter() - start < seconds / repeats:
            obs, _ = env.reset(seed=seed)
            expert.reset()
            seed += 1
            for _ in range(env.max_episode_steps):
                action = expert.act(obs)
                t0 = time.perf_counter()
                obs, *_ = env.step(action)
                stepping += time.perf_counter() - t0
                steps += 1
        rates.append(steps / stepping)
    return statistics.median(rates)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("cfgail", help="the cfgail binary, for `cfgail bench env --json`")
    parser.add_argument("--seconds", type=float, default=3.0, help="measuring time per task")
    parser.add_argument("--repeats", type=int, default=3, help="measurements per task (median)")
    args = parser.parse_args()
    native = json.loads(subprocess.run(
        [args.cfgail, "bench", "env", "--json", "--seconds", str(args.seconds),
         "--repeats", str(args.repeats)], check=True, capture_output=True, text=True).stdout)
    print(f"{'task':<18} {'python steps/s':>15} {'C++ steps/s':>12} {'python/C++':>11}")
    for task in cfgail.env_names():
        py = python_rate(task, args.seconds, args.repeats)
        cpp = native["tasks"][task]["env_steps_per_s"]
        print(f"{task:<18} {py:>15.0f} {cpp:>12.0f} {py / cpp:>11.2f}")


if __name__ == "__main__":
    main()
