// python (internal): the parts of the native module _cfgail, each bound by one function, and the
// env object that the env and expert bindings share.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <memory>

#include "cfgail/env/goal_env.h"
#include "cfgail/expert/policy.h"

namespace cfgail::python {

// A task's env as Python holds it. Reset without a seed takes the next one: 0, 1, 2, ...
struct PyEnv {
  std::unique_ptr<env::GoalEnv> env;
  uint64_t next_seed = 0;
};

// policy.Act on an obs dict of obs_dim / goal_dim arrays -> action [action_dim], the GIL released.
pybind11::array_t<double> Act(expert::Policy& policy, const pybind11::handle& obs, int obs_dim,
                              int goal_dim);

// Env (make, reset, step, compute_reward, dims), env_names, split_seed.
void BindEnv(pybind11::module_& m);
// expert(name) and expert(env): the scripted experts.
void BindExpert(pybind11::module_& m);
// read_dataset and write_dataset: Minari-layout datasets.
void BindData(pybind11::module_& m);
// load_policy(run_dir): a trained run's deterministic policy.
void BindPolicy(pybind11::module_& m);

}  // namespace cfgail::python
