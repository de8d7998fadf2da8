// python: load_policy(run_dir), a trained run's checkpointed deterministic policy (what `cfgail
// eval` runs), with act(obs) -> action [4], the GIL released during inference and the policy's
// lock held (its action cache is not safe to share between threads). The run is opened
// as `cfgail eval` opens it (train::Trainer::Open): its lock is held while the policy lives.
#include <pybind11/stl.h>

#include "cfgail/env/goal_env.h"
#include "cfgail/train/trainer.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace cfgail::python {
namespace {

struct PyPolicy {
  std::unique_ptr<train::Trainer> run;
  int obs_dim = 0, goal_dim = 0;
  ObjectLock lock = std::make_shared<std::mutex>();
};

PyPolicy Load(const std::string& run_dir) {
  PyPolicy p;
  {
    py::gil_scoped_release free;
    p.run = train::Trainer::Open(run_dir, LockMode::kRead);
  }
  const std::unique_ptr<env::GoalEnv> env = env::MakeEnv(p.run->Config().env);
  p.obs_dim = env->ObsDim();
  p.goal_dim = env->GoalDim();
  return p;
}

}  // namespace

void BindPolicy(py::module_& m) {
  py::class_<PyPolicy>(m, "Policy", "A trained run's deterministic policy: act(obs) -> action [4]")
      .def(
          "act",
          [](PyPolicy& p, const py::handle& obs) {
            return Act(p.run->Policy(), p.lock, obs, p.obs_dim, p.goal_dim);
          },
          py::arg("obs"), "The policy's action for an obs dict (no exploration)")
      .def(
          "reset", [](PyPolicy& p) { Exclusively(p.lock, [&] { p.run->Policy().Reset(); }); },
          "Call at the start of each episode")
      .def_property_readonly("env", [](const PyPolicy& p) { return p.run->Config().env; })
      .def_property_readonly(
          "method", [](const PyPolicy& p) { return train::MethodName(p.run->Config().method); })
      .def_property_readonly("epoch", [](const PyPolicy& p) { return p.run->EpochsDone(); });
  m.def("load_policy", &Load, py::arg("run_dir"),
        "Load the checkpointed policy of a run directory (as `cfgail eval` does)");
}

}  // namespace cfgail::python
