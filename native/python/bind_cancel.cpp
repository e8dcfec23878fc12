#include "bind.h"

#include "livecanvas/cancel.h"
#include "livecanvas/thread_limit.h"

#include <memory>
#include <stdexcept>
#include <string>

namespace py = pybind11;

namespace livecanvas::python {

namespace {

// A CancelFlag that Python makes current for the native calls inside a `with` block.
struct PyCancelFlag {
  CancelFlag flag;
  std::unique_ptr<CancelScope> scope;
};

// A cap on "all cores" that Python makes current for the native calls inside a `with` block.
struct PyThreadLimit {
  int limit;
  std::unique_ptr<ThreadLimitScope> scope;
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

  py::class_<PyThreadLimit>(m, "ThreadLimit",
                            "Caps the threads of native calls made inside `with ThreadLimit(n):` on this thread: "
                            "a call given threads=0 (all cores) uses at most n; an explicit count is taken as asked. "
                            "Results never depend on it, only the speed.")
      .def(py::init([](int limit) {
             if (limit < 1) throw std::invalid_argument("ThreadLimit: the limit must be >= 1, got " + std::to_string(limit));
             return PyThreadLimit{limit, nullptr};
           }),
           py::arg("limit"))
      .def_property_readonly("limit", [](const PyThreadLimit& t) { return t.limit; })
      .def("__enter__",
           [](PyThreadLimit& t) -> PyThreadLimit& {
             if (t.scope) throw std::invalid_argument("ThreadLimit: already entered");
             t.scope = std::make_unique<ThreadLimitScope>(t.limit);
             return t;
           },
           py::return_value_policy::reference)
      .def("__exit__", [](PyThreadLimit& t, const py::object&, const py::object&, const py::object&) {
        t.scope.reset();
        return false;
      });
  m.def("threads_for", &threads_for, py::arg("threads") = 0,
        "The threads a native call given `threads` works on here: threads itself when > 0, for 0 all cores within "
        "the current ThreadLimit.");
}

}  // namespace livecanvas::python
