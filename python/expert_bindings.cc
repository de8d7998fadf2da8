// python: the scripted experts. expert(env) is the task's expert on that env (the Slide expert
// plans on its simulator state), as `cfgail demos` records it; expert(name) is the stateless rule
// of the task (for FetchSlide the plain striker). act(obs) -> action [4], the GIL released; an
// expert of an env takes its turn on the env's lock.
#include "cfgail/expert/policy.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace cfgail::python {
namespace {

// expert::ExpertAction of one task as a Policy
class StatelessExpert : public expert::Policy {
 public:
  explicit StatelessExpert(std::string env_name) : env_name_(std::move(env_name)) {}
  std::vector<double> Act(const env::GoalObservation& obs) override {
    return expert::ExpertAction(env_name_, obs);
  }
  std::string Name() const override { return "scripted-" + env_name_; }

 private:
  std::string env_name_;
};

// a policy with the dims of its task's observations, and the lock of the state it acts on
struct PyExpert {
  std::unique_ptr<expert::Policy> policy;
  int obs_dim = 0, goal_dim = 0;
  ObjectLock lock = std::make_shared<std::mutex>();
};

}  // namespace

py::array_t<double> Act(expert::Policy& policy, const ObjectLock& lock, const py::handle& obs,
                        int obs_dim, int goal_dim) {
  const env::GoalObservation o = DictToObs(obs, obs_dim, goal_dim);
  std::vector<double> action = Exclusively(lock, [&] { return policy.Act(o); });
  const auto n = static_cast<py::ssize_t>(action.size());
  return ToArray(std::move(action), {n});
}

void BindExpert(py::module_& m) {
  py::class_<PyExpert>(m, "Expert", "A scripted expert: act(obs) -> action [4]")
      .def(
          "act",
          [](PyExpert& e, const py::handle& obs) {
            return Act(*e.policy, e.lock, obs, e.obs_dim, e.goal_dim);
          },
          py::arg("obs"), "The expert's action for an obs dict")
      .def(
          "reset", [](PyExpert& e) { Exclusively(e.lock, [&] { e.policy->Reset(); }); },
          "Call at the start of each episode")
      .def_property_readonly("name", [](const PyExpert& e) { return e.policy->Name(); });
  m.def(
      "expert",
      [](const std::string& name) {
        const std::unique_ptr<env::GoalEnv> probe = env::MakeEnv(name);  // checks the name, dims
        return PyExpert{std::make_unique<StatelessExpert>(name), probe->ObsDim(), probe->GoalDim()};
      },
      py::arg("name"), "The stateless scripted rule of a task (FetchSlide: the plain striker)");
  m.def(
      "expert",
      [](PyEnv& env) {
        return PyExpert{expert::MakeExpert(*env.env), env.env->ObsDim(), env.env->GoalDim(),
                        env.lock};
      },
      py::arg("env"), py::keep_alive<0, 1>(),
      "The task's expert on this env, as `cfgail demos` records it (call reset() each episode)");
}

}  // namespace cfgail::python
