// walkrun's typed C++ errors as the Python exceptions of walkrun/_errors.py (ScenarioError, PlanningError and
// PlanFormatError subclass ValueError; FileError subclasses OSError), with the fields the C++ types carry.
#include "bindings.h"

#include "walkrun/core/errors.h"
#include "walkrun/io/plan_reader.h"

namespace walkrun::python {

namespace {

/// Raises walkrun._errors.<name>(*args) as the pending Python exception.
void raise(const char* name, const py::tuple& args) {
  const py::object cls = py::module_::import("walkrun._errors").attr(name);
  const py::object exc = cls(*args);
  PyErr_SetObject(cls.ptr(), exc.ptr());
}

}  // namespace

void init_errors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ScenarioError& e) {
      raise("ScenarioError", py::make_tuple(e.what(), e.field(), e.expected(), e.got()));
    } catch (const PlanningError& e) {
      raise("PlanningError", py::make_tuple(e.what(), e.sequence() ? py::object(py::int_(*e.sequence())) : py::none(),
                                            e.where(), e.reason(), e.limit()));
    } catch (const PlanFormatError& e) {
      raise("PlanFormatError", py::make_tuple(e.what(), e.file(), e.field(), e.expected(), e.got()));
    } catch (const FileError& e) {
      raise("FileError", py::make_tuple(e.what()));
    }
  });
}

}  // namespace walkrun::python
