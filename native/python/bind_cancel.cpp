#include "bind.h"

#include "livecanvas/cancel.h"

#include <memory>

namespace py = pybind11;

namespace livecanvas::python {

namespace {

// A CancelFlag that Python makes current for the native calls inside a `with` block.
struct PyCancelFlag {
  CancelFlag flag;
  std::unique_ptr<CancelScope> scope;
};

}  // namespace

void bind_cancel(py::module_& m) {
  py::register_exception<Cancelled>(m, "Cancelled");
  py::class_<PyCancelFlag>(m, "CancelFlag",
                           "Stops long native work early: inside `with flag:`, the drawing's tile loops and the "
                           "painterly, mosaic and stipple planners raise Cancelled once flag.cancel() was called "
                           "(from any thread).")
      .def(py::init<>())
      .def("cancel", [](PyCancelFlag& f) { f.flag.cancel(); })
      .def_property_readonly("cancelled", [](const PyCancelFlag& f) { return cancelled(&f.flag); })
      .def("__enter__",
           [](PyCancelFlag& f) -> PyCancelFlag& {
             if (f.scope) throw std::invalid_argument("CancelFlag: already entered");
             f.scope = std::make_unique<CancelScope>(&f.flag);
             return f;
           },
           py::return_value_policy::reference)
      .def("__exit__", [](PyCancelFlag& f, const py::object&, const py::object&, const py::object&) {
        f.scope.reset();
        return false;
      });
}

}  // namespace livecanvas::python
