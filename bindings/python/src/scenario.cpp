// walkrun.Scenario: load_scenario (YAML file), parse_scenario (YAML text; Scenario.from_dict writes a dict as YAML
// flow text and parses it here, so both paths share one validation and its messages).
#include "bindings.h"

#include <pybind11/stl.h>

#include "walkrun/core/provenance.h"
#include "walkrun/io/scenario_yaml.h"

namespace walkrun::python {

void init_scenario(py::module_& m) {
  py::class_<ScenarioHandle, std::shared_ptr<ScenarioHandle>>(m, "Scenario", R"doc(
A validated scenario (docs/formats.md): robot, gait parameters, start stance and the walk/run sequences.

Make one with walkrun.load_scenario(path) or walkrun.Scenario.from_dict(d); it is immutable.
)doc")
      .def_property_readonly("source", [](const ScenarioHandle& s) { return s.source; },
                             "Where the scenario came from: its file path, or '<dict>' / '<yaml>'.")
      .def_property_readonly("content_hash",
                             [](const ScenarioHandle& s) { return format_scenario_hash(scenario_content_hash(s.scenario)); },
                             "The scenario's content hash 'fnv1a64:…' that every output file records (provenance).")
      .def_property_readonly("gaits",
                             [](const ScenarioHandle& s) {
                               std::vector<std::string> g;
                               for (const Sequence& q : s.scenario.sequences) g.emplace_back(to_string(q.gait));
                               return g;
                             },
                             "The gait of each sequence, e.g. ['walk', 'run', 'walk'].")
      .def_property_readonly("mass", [](const ScenarioHandle& s) { return s.scenario.robot.mass; }, "robot.mass (kg).")
      .def("to_yaml", [](const ScenarioHandle& s) { return scenario_yaml(s.scenario); },
           "The scenario as YAML text, every key explicit, numbers in round-trip form (parses back to the same "
           "scenario).")
      .def("__repr__", [](const ScenarioHandle& s) {
        std::string g;
        for (const Sequence& q : s.scenario.sequences) g += std::string(g.empty() ? "" : ", ") + to_string(q.gait);
        return "<walkrun.Scenario " + s.source + ": " + g + ">";
      });

  m.def(
      "load_scenario",
      [](const std::string& path) { return std::make_shared<ScenarioHandle>(ScenarioHandle{load_scenario(path), path}); },
      py::arg("path"), "Reads and validates a scenario YAML file.");
  m.def(
      "parse_scenario",
      [](const std::string& yaml, const std::string& source) {
        return std::make_shared<ScenarioHandle>(ScenarioHandle{parse_scenario(yaml), source});
      },
      py::arg("yaml"), py::arg("source") = "<yaml>", "Parses and validates scenario YAML text.");
}

}  // namespace walkrun::python
