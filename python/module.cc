// python: the native module _cfgail, which python/cfgail/__init__.py wraps. cfgail::Error (a bad
// task name, action, file or run) reaches Python as ValueError.
#include <pybind11/pybind11.h>

#include "cfgail/core/error.h"
#include "python/bindings.h"

PYBIND11_MODULE(_cfgail, m) {
  m.doc() =
      "cfgail's native bindings: Fetch envs, scripted experts, Minari datasets, trained policies";
  pybind11::register_exception<cfgail::Error>(m, "Error", PyExc_ValueError);
  cfgail::python::BindEnv(m);
  cfgail::python::BindExpert(m);
  cfgail::python::BindData(m);
  cfgail::python::BindPolicy(m);
}
