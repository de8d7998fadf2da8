// python (internal): numpy arrays in and out of the bindings. Out: a std::vector moved into the
// array's owner, no copy. In: a C-contiguous float64 view of the caller's array (a float32 or
// strided array is converted once), its shape and values checked, ValueError naming the argument.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "cfgail/env/goal_env.h"

namespace cfgail::python {

namespace py = pybind11;
using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// `values` as a numpy array of `shape` (its product must be values.size()), owning the vector.
template <typename T>
py::array_t<T> ToArray(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto* owned = new std::vector<T>(std::move(values));
  py::capsule owner(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owned->data(), owner);
}

// "(4,)" / "(2, 3)" of an array's shape
std::string ShapeText(const py::array& a);

// `value` as float64, which must have `shape` (-1: any length in that axis) and finite values;
// throws ValueError "<name>: expected shape (4,), got (3,)" or "<name>[2] is nan: expected
// finite values".
Doubles CheckedArray(const py::handle& value, const std::string& name,
                     const std::vector<py::ssize_t>& shape);

// The obs dict {observation, achieved_goal, desired_goal} of a GoalObservation (arrays owned,
// no copies), and back; the dims are checked against obs_dim and goal_dim.
py::dict ObsToDict(env::GoalObservation&& obs);
env::GoalObservation DictToObs(const py::handle& obs, int obs_dim, int goal_dim);

}  // namespace cfgail::python
