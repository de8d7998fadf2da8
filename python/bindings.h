// python (internal): the parts of the native module _cfgail, each bound by one function, and the
// env object that the env and expert bindings share.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"

namespace cfgail::viz {
class Renderer;
}

namespace cfgail::python {

// One object's turn: threads sharing an env, an expert or a policy call it one at a time, since
// its native state (MuJoCo's data, a policy's action cache) is not safe to share.
using ObjectLock = std::shared_ptr<std::mutex>;

// f() with the GIL released and `lock` held. The GIL goes first, so that a thread waiting for
// the object lets the others run Python.
template <typename F>
auto Exclusively(const ObjectLock& lock, F&& f) {
  pybind11::gil_scoped_release free;
  std::lock_guard<std::mutex> turn(*lock);
  return std::forward<F>(f)();
}

// A task's env as Python holds it. Reset without a seed takes the next one: 0, 1, 2, ...
// `renderer` draws its frames (made by the first render, again when the size or camera changes).
struct PyEnv {
  std::unique_ptr<env::GoalEnv> env;
  uint64_t next_seed = 0;
  ObjectLock lock = std::make_shared<std::mutex>();  // shared with the experts that plan on it
  std::shared_ptr<viz::Renderer> renderer;
  std::string renderer_key;  // "<width>x<height> <camera>" of `renderer`
};

// policy.Act on an obs dict of obs_dim / goal_dim arrays -> action [action_dim], the GIL released
// and `lock` held.
pybind11::array_t<double> Act(expert::Policy& policy, const ObjectLock& lock,
                              const pybind11::handle& obs, int obs_dim, int goal_dim);

// Env (make, reset, step, compute_reward, dims), env_names, split_seed.
void BindEnv(pybind11::module_& m);
// expert(name) and expert(env): the scripted experts.
void BindExpert(pybind11::module_& m);
// read_dataset and write_dataset: Minari-layout datasets.
void BindData(pybind11::module_& m);
// load_policy(run_dir): a trained run's deterministic policy.
void BindPolicy(pybind11::module_& m);

}  // namespace cfgail::python
