#pragma once
// Shared declarations of the pybind11 module walkrun._walkrun (bindings/python/src/*.cpp): the handles the module
// exposes and the JSON → Python conversion. Not installed; the Python API is documented in walkrun/__init__.py and
// docs/python.md.
#include <pybind11/pybind11.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "walkrun/core/plan.h"
#include "walkrun/core/scenario.h"

namespace walkrun::python {

namespace py = pybind11;

/// A validated scenario and where it came from (a file path, or "<dict>" / "<yaml>").
struct ScenarioHandle {
  Scenario scenario;
  std::string source;
};

/// An immutable Plan shared by the Python objects that use it, with the global-system figures of plan.json when it
/// was planned here (null when it was loaded).
struct PlanHandle {
  std::shared_ptr<const Plan> plan;
  nlohmann::json global_system;  ///< global_system_json(), or null
  std::string source;            ///< the scenario's source, or the plan.json it was loaded from
};

/// The samples of Plan.sample: the arrays Python sees are views of this storage (their base is the Samples object).
struct SamplesHandle {
  std::shared_ptr<PlanSamples> data = std::make_shared<PlanSamples>();
};

/// A JSON value as the equivalent Python object (dict, list, str, int, float, bool, None).
[[nodiscard]] py::object to_python(const nlohmann::json& j);

void init_errors(py::module_& m);
void init_scenario(py::module_& m);
void init_plan(py::module_& m);
void init_verify(py::module_& m);
void init_simulate(py::module_& m);

}  // namespace walkrun::python
