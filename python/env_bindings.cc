// python: the Env class (Gymnasium GoalEnv semantics: reset -> (obs, info), step -> (obs, reward,
// terminated, truncated, info), a vectorised compute_reward, render), env_names and split_seed. The
// GIL is released while MuJoCo steps, and the env's lock held: threads sharing one env take turns.
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <utility>

#include "cfgail/core/rng.h"
#include "cfgail/env/fetch_env.h"
#include "cfgail/viz/renderer.h"
#include "python/arrays.h"
#include "python/bindings.h"

namespace cfgail::python {
namespace {

py::tuple Reset(PyEnv& e, const py::object& seed, const py::object& /*options*/) {
  if (!seed.is_none()) {
    // a Python or numpy integer, 0 .. 2^64 - 1
    const bool integer = PyIndex_Check(seed.ptr()) && !py::isinstance<py::bool_>(seed);
    const py::int_ value = integer ? py::int_(seed) : py::int_(-1);
    if (value.attr("__lt__")(0).cast<bool>() ||
        value.attr("__ge__")(py::int_(1).attr("__lshift__")(64)).cast<bool>()) {
      throw py::value_error("seed: expected an integer from 0 to 2**64 - 1, got " +
                            py::repr(seed).cast<std::string>());
    }
    e.next_seed = value.cast<uint64_t>();
  }
  const uint64_t use = e.next_seed++;
  env::GoalObservation obs = Exclusively(e.lock, [&] { return e.env->Reset(use); });
  return py::make_tuple(ObsToDict(std::move(obs)), py::dict());
}

py::tuple Step(PyEnv& e, const py::handle& action) {
  const int dim = e.env->ActionDim();
  const Doubles a = CheckedArray(action, "action", {dim});
  std::vector<double> values(static_cast<size_t>(dim));
  std::memcpy(values.data(), a.data(), sizeof(double) * dim);
  env::StepResult r = Exclusively(e.lock, [&] { return e.env->Step(values); });
  py::dict info;
  info["is_success"] = r.is_success ? 1.0 : 0.0;
  return py::make_tuple(ObsToDict(std::move(r.obs)), r.reward, r.terminated, r.truncated, info);
}

// achieved, desired [..., goal_dim] -> reward [...] (a float for one goal pair)
py::object ComputeReward(const PyEnv& e, const py::handle& achieved, const py::handle& desired,
                         const py::handle& /*info*/) {
  const int gd = e.env->GoalDim();
  const Doubles a = Doubles::ensure(achieved), d = Doubles::ensure(desired);
  if (!a || !d) throw py::value_error("compute_reward: expected arrays of goals");
  if (ShapeText(a) != ShapeText(d)) {
    throw py::value_error("compute_reward: achieved_goal " + ShapeText(a) + " and desired_goal " +
                          ShapeText(d) + " differ in shape");
  }
  if (a.ndim() < 1 || a.shape(a.ndim() - 1) != gd) {
    throw py::value_error("compute_reward: expected goals of shape (..., " + std::to_string(gd) +
                          "), got " + ShapeText(a));
  }
  // a goal of nan or inf reaches nothing: refused, as step refuses such actions
  for (const auto& [goals, name] :
       {std::pair{&a, "achieved_goal"}, std::pair{&d, "desired_goal"}}) {
    for (py::ssize_t k = 0; k < goals->size(); ++k) {
      if (!std::isfinite(goals->data()[k])) {
        throw py::value_error(std::string("compute_reward: ") + name + " holds " +
                              py::repr(py::float_(goals->data()[k])).cast<std::string>() +
                              ": expected finite values");
      }
    }
  }
  const py::ssize_t n = a.size() / gd;
  std::vector<double> reward(static_cast<size_t>(n));
  e.env->ComputeReward(a.data(), d.data(), static_cast<int>(n), reward.data());
  if (a.ndim() == 1) return py::float_(reward[0]);
  std::vector<py::ssize_t> shape(a.shape(), a.shape() + a.ndim() - 1);
  return ToArray(std::move(reward), shape);
}

// the env's current state as Gymnasium-Robotics draws it: uint8 [height, width, 3]
py::array_t<uint8_t> Render(PyEnv& e, int width, int height, const std::string& camera) {
  auto* fetch = dynamic_cast<env::FetchEnv*>(e.env.get());
  if (!fetch) throw py::value_error("render: " + e.env->Name() + " has no MuJoCo scene to draw");
  viz::Frame frame = Exclusively(e.lock, [&] {
    const std::string key = std::to_string(width) + "x" + std::to_string(height) + " " + camera;
    if (!e.renderer || e.renderer_key != key) {
      e.renderer.reset();  // its GL context before the next one's
      e.renderer = std::make_shared<viz::Renderer>(*fetch, width, height, camera);
      e.renderer_key = key;
    }
    return e.renderer->Render();
  });
  return ToArray(std::move(frame.rgb), {frame.height, frame.width, 3});
}

}  // namespace

void BindEnv(py::module_& m) {
  py::class_<PyEnv>(m, "Env", "A Fetch task with the Gymnasium GoalEnv API (see cfgail.make)")
      .def(py::init([](const std::string& name) { return PyEnv{env::MakeEnv(name)}; }),
           py::arg("name"))
      .def(
          "reset", &Reset, py::arg("seed") = py::none(), py::arg("options") = py::none(),
          "Start an episode; returns (obs, info). Without a seed, the previous seed + 1 (first 0).")
      .def("step", &Step, py::arg("action"),
           "Apply action [4] (clipped to [-1, 1]); returns (obs, reward, terminated, truncated, "
           "info) with info['is_success'] 1.0 or 0.0")
      .def("render", &Render, py::arg("width") = 480, py::arg("height") = 480,
           py::arg("camera") = viz::kDefaultCamera,
           "The current state drawn offscreen (headless EGL) as Gymnasium-Robotics draws it, "
           "its goal a red sphere: uint8 array [height, width, 3]; width and height even, "
           "16..4096; camera 'default' (Gymnasium-Robotics' view) or a camera of the model")
      .def("compute_reward", &ComputeReward, py::arg("achieved_goal"), py::arg("desired_goal"),
           py::arg("info") = py::none(), "Sparse reward of goal pairs [..., 3] -> [...]: 0 or -1")
      .def_property_readonly("name", [](const PyEnv& e) { return e.env->Name(); })
      .def_property_readonly("obs_dim", [](const PyEnv& e) { return e.env->ObsDim(); })
      .def_property_readonly("goal_dim", [](const PyEnv& e) { return e.env->GoalDim(); })
      .def_property_readonly("action_dim", [](const PyEnv& e) { return e.env->ActionDim(); })
      .def_property_readonly("max_episode_steps",
                             [](const PyEnv& e) { return e.env->MaxEpisodeSteps(); })
      .def_property_readonly("distance_threshold",
                             [](const PyEnv& e) { return e.env->DistanceThreshold(); });
  m.def("env_names", &env::EnvNames, "The task names make() accepts");
  m.def("split_seed", &SplitSeed, py::arg("seed"), py::arg("stream"),
        "The seed of stream `stream` split from `seed` (episode i of `cfgail demos --seed S` "
        "resets with split_seed(S, i))");
}

}  // namespace cfgail::python
