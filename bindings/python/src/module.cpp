// The pybind11 module walkrun._walkrun; the package walkrun (walkrun/__init__.py) re-exports it with docstrings.
#include "bindings.h"

#include "walkrun/core/provenance.h"

PYBIND11_MODULE(_walkrun, m) {
  m.doc() = "walkrun's C++ core (pybind11); use the package `walkrun`, which wraps this module.";
  m.attr("__version__") = walkrun::version();
  m.attr("revision") = walkrun::git_revision();
  walkrun::python::init_errors(m);
  walkrun::python::init_scenario(m);
  walkrun::python::init_plan(m);
  walkrun::python::init_verify(m);
  walkrun::python::init_simulate(m);
}
