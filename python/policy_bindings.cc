// python: load_policy(run_dir), a trained run's checkpointed deterministic policy (what `cfgail
// eval` runs), loaded on its own (eval::SavedPolicy: no replay buffers or demos), with act(obs)
// -> action [4] (the GIL released during inference and the policy's lock held: its action cache
// is not safe to share between threads), state_dict() of numpy arrays and the run's config. The
// run's lock is held, shared, while the policy lives.
#include <pybind11/stl.h>

#include "cfgail/env/goal_env.h"
#include "cfgail/eval/saved_policy.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace cfgail::python {
namespace {

struct PyPolicy {
  std::unique_ptr<eval::SavedPolicy> run;
  ObjectLock lock = std::make_shared<std::mutex>();
};

PyPolicy Load(const std::string& run_dir) {
  PyPolicy p;
  py::gil_scoped_release free;
  p.run = eval::SavedPolicy::Load(run_dir);
  return p;
}

// name -> numpy array (float32, or float64 for the normalisers' statistics), a copy
py::dict StateDict(PyPolicy& p) {
  const std::vector<train::NamedArray> arrays = Exclusively(p.lock, [&] { return p.run->State(); });
  py::dict out;
  for (const train::NamedArray& a : arrays) {
    const std::vector<py::ssize_t> shape(a.shape.begin(), a.shape.end());
    if (a.float64) {
      out[py::str(a.name)] = ToArray(std::vector<double>(a.values), shape);
    } else {
      out[py::str(a.name)] = ToArray(std::vector<float>(a.values.begin(), a.values.end()), shape);
    }
  }
  return out;
}

}  // namespace

void BindPolicy(py::module_& m) {
  py::class_<PyPolicy>(m, "Policy", "A trained run's deterministic policy: act(obs) -> action [4]")
      .def(
          "act",
          [](PyPolicy& p, const py::handle& obs) {
            return Act(p.run->Policy(), p.lock, obs, p.run->Env().ObsDim(), p.run->Env().GoalDim());
          },
          py::arg("obs"), "The policy's action for an obs dict (no exploration)")
      .def(
          "reset", [](PyPolicy& p) { Exclusively(p.lock, [&] { p.run->Policy().Reset(); }); },
          "Call at the start of each episode")
      .def("state_dict", &StateDict,
           "What act computes with, as numpy arrays by name: 'obs_norm.mean', 'obs_norm.std', "
           "'goal_norm.mean', 'goal_norm.std' (float64; normalise(x) = clip((clip(x, +-clip_raw) "
           "- mean) / max(std, eps), +-clip_range) with config['normaliser']), the actor "
           "'actor.<i>.weight' / 'actor.<i>.bias' (torch.nn.Sequential names: Linear layers, "
           "ReLU between, Tanh last; input (s, g) normalised), and for cf-goalgail e_m "
           "'scm.m_encoder.<i>.*' (its output's first m_dim values on (s, g, mu_u*)) and "
           "'scm.mu_u_star', the actor's input then (s, g, m) or m (config['policy_input'])")
      .def_property_readonly(
          "config",
          [](const PyPolicy& p) {
            return py::module_::import("json").attr("loads")(p.run->Config().ToJson().dump());
          })
      .def_property_readonly("env", [](const PyPolicy& p) { return p.run->Config().env; })
      .def_property_readonly(
          "method", [](const PyPolicy& p) { return train::MethodName(p.run->Config().method); })
      .def_property_readonly("epoch", [](const PyPolicy& p) { return p.run->Epoch(); });
  m.def("load_policy", &Load, py::arg("run_dir"),
        "Load the checkpointed policy of a run directory (the one `cfgail eval` runs)");
}

}  // namespace cfgail::python
