"""`pip install .` in a fresh venv: the wheel that pip builds from the source tree (scikit-build-core
over the project's CMake, pyproject.toml) installs with its dependency (numpy) into a new venv, and
there, from another directory and without PYTHONPATH, `import cfgail` finds the installed package
(not build/python), an env steps, the expert succeeds, Gymnasium-less spaces work, and the
package's metadata carries CMakeLists.txt's version.

It runs offline: the wheel is built with .venv's pinned scikit-build-core (--no-build-isolation,
which is what pip's isolated build installs first), and numpy comes from the wheel scripts/setup.sh
downloads into .venv/wheels. The build reuses build/wheel/ (pyproject.toml's build-dir).

usage: /usr/bin/python3 install_test.py SOURCE_DIR
"""
import os
import re
import subprocess
import sys
import tempfile
import unittest

SOURCE = None

CHECK = """
import importlib.metadata, os, sys
import cfgail
print(os.path.realpath(cfgail.__file__))
print(importlib.metadata.version("cfgail"))
env = cfgail.make("FetchPush")
expert = cfgail.expert(env)
obs, info = env.reset(seed=0)
for t in range(env.max_episode_steps):
    obs, reward, terminated, truncated, info = env.step(expert.act(obs))
print(info["is_success"], env.observation_space["observation"].shape)
"""


def run(*args, **kwargs):
    """Runs a command, failing the test with its output on a non-zero exit; returns stdout."""
    r = subprocess.run(args, capture_output=True, text=True, **kwargs)
    if r.returncode != 0:
        raise AssertionError(f"{' '.join(args)}: exit {r.returncode}\n{r.stdout[-3000:]}\n"
                             f"{r.stderr[-3000:]}")
    return r.stdout


class InstallTest(unittest.TestCase):
    def test_pip_install_into_a_fresh_venv(self):
        tool = os.path.join(SOURCE, ".venv", "bin", "pip")
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        with tempfile.TemporaryDirectory(prefix="cfgail_install_test_") as tmp:
            wheels = os.path.join(tmp, "wheels")
            run(tool, "wheel", SOURCE, "--no-deps", "--no-build-isolation", "-w", wheels, env=env)
            built = [w for w in os.listdir(wheels) if w.startswith("cfgail-")]
            self.assertEqual(len(built), 1, built)
            venv = os.path.join(tmp, "venv")
            run(sys.executable, "-m", "venv", venv)
            python = os.path.join(venv, "bin", "python")
            # the wheel with its declared dependency, from local wheels only
            run(python, "-m", "pip", "install", "-q", "--no-index", "--disable-pip-version-check",
                "--find-links", wheels, "--find-links", os.path.join(SOURCE, ".venv", "wheels"),
                "cfgail", env=env)
            elsewhere = os.path.join(tmp, "elsewhere")
            os.makedirs(elsewhere)
            where, version, result = run(python, "-c", CHECK, cwd=elsewhere,
                                         env=env).strip().splitlines()
            self.assertTrue(where.startswith(os.path.realpath(venv) + os.sep), where)
            with open(os.path.join(SOURCE, "CMakeLists.txt")) as f:
                declared = re.search(r"project\(cfgail VERSION ([0-9.]+)", f.read()).group(1)
            self.assertEqual(version, declared)
            self.assertEqual(result, "1.0 (25,)")


if __name__ == "__main__":
    SOURCE = os.path.abspath(sys.argv.pop(1))
    unittest.main()
