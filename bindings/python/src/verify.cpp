// walkrun.verify: the certificates of a plan (certify(), from the plan alone), or the whole verification suite of a
// scenario (verify_scenario()), both as the verify.json document (verify_json()) so that every figure appears with its
// bound and pass/fail exactly as `walkrun verify` writes it.
#include "bindings.h"

#include "walkrun/verify/verify.h"

namespace walkrun::python {

void init_verify(py::module_& m) {
  m.def(
      "certify",
      [](const PlanHandle& p) {
        nlohmann::json j;
        {
          py::gil_scoped_release unlocked;
          VerifyReport report;
          report.options.ode = report.options.solvers = report.options.quadrature = report.options.symbolic = false;
          report.certificates = certify(*p.plan);
          report.scenario_hash = p.plan->constants().scenario_hash;
          j = verify_json(report, p.source);
        }
        // Only what certify() computes: the cross-checks did not run, and the plan carries no solver figures.
        for (const char* key : {"ode", "solvers", "quadrature", "symbolic", "global_system"}) j.erase(key);
        return to_python(j);
      },
      py::arg("plan"), "verify.json's verdict and certificates of a plan (walkrun::certify), as a dict.");
  m.def(
      "verify_scenario",
      [](const ScenarioHandle& s, bool ode, bool solvers, bool quadrature, bool symbolic, int symbolic_samples) {
        nlohmann::json j;
        {
          py::gil_scoped_release unlocked;
          VerifyOptions o;
          o.ode = ode;
          o.solvers = solvers;
          o.quadrature = quadrature;
          o.symbolic = symbolic;
          o.symbolic_samples = symbolic_samples;
          j = verify_json(verify_scenario(s.scenario, o), s.source);
        }
        return to_python(j);
      },
      py::arg("scenario"), py::arg("ode"), py::arg("solvers"), py::arg("quadrature"), py::arg("symbolic"),
      py::arg("symbolic_samples"), "The verify.json document of walkrun::verify_scenario, as a dict.");
}

}  // namespace walkrun::python
