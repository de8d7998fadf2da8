#include "python/arrays.h"

#include <cmath>
#include <cstring>

namespace cfgail::python {

std::string ShapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    text += (i ? ", " : "") + std::to_string(a.shape(i));
  }
  return text + (a.ndim() == 1 ? ",)" : ")");
}

Doubles CheckedArray(const py::handle& value, const std::string& name,
                     const std::vector<py::ssize_t>& shape) {
  // a float64 view (converting only when the caller's array is of another dtype or layout)
  Doubles a;
  try {
    a = Doubles::ensure(value);
  } catch (const py::error_already_set&) {
    a = Doubles();
  }
  if (!a) throw py::value_error(name + ": expected an array of numbers");
  bool fits = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (size_t i = 0; fits && i < shape.size(); ++i) fits = shape[i] < 0 || a.shape(i) == shape[i];
  if (!fits) {
    std::string expected = "(";
    for (size_t i = 0; i < shape.size(); ++i) {
      expected += (i ? ", " : "") + (shape[i] < 0 ? std::string("n") : std::to_string(shape[i]));
    }
    expected += shape.size() == 1 ? ",)" : ")";
    throw py::value_error(name + ": expected shape " + expected + ", got " + ShapeText(a));
  }
  // finite values only
  const double* data = a.data();
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(data[i])) {
      throw py::value_error(name + "[" + std::to_string(i) + "] is " + std::to_string(data[i]) +
                            ": expected finite values");
    }
  }
  return a;
}

py::dict ObsToDict(env::GoalObservation&& obs) {
  auto array = [](std::vector<double>&& v) {
    const auto n = static_cast<py::ssize_t>(v.size());
    return ToArray(std::move(v), {n});
  };
  py::dict d;
  d["observation"] = array(std::move(obs.observation));
  d["achieved_goal"] = array(std::move(obs.achieved_goal));
  d["desired_goal"] = array(std::move(obs.desired_goal));
  return d;
}

env::GoalObservation DictToObs(const py::handle& obs, int obs_dim, int goal_dim) {
  if (!py::isinstance<py::dict>(obs)) {
    throw py::value_error("obs: expected a dict with observation, achieved_goal, desired_goal");
  }
  const py::dict d = py::reinterpret_borrow<py::dict>(obs);
  // one field: present, of its length, copied in one block
  auto field = [&](const char* key, int dim) {
    if (!d.contains(key)) throw py::value_error(std::string("obs: missing key '") + key + "'");
    const Doubles a = CheckedArray(d[key], std::string("obs['") + key + "']", {dim});
    std::vector<double> v(static_cast<size_t>(dim));
    std::memcpy(v.data(), a.data(), sizeof(double) * dim);
    return v;
  };
  return {field("observation", obs_dim), field("achieved_goal", goal_dim),
          field("desired_goal", goal_dim)};
}

}  // namespace cfgail::python
