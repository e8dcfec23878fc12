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

// `with held:` opens the scope make_scope(held) returns and closes it on the way out, whatever
// leaves the block; entering it again while open is refused (nesting takes another object, so
// each block closes the scope it opened).
template <class Held, class MakeScope>
void def_with_block(py::class_<Held>& cls, const std::string& name, MakeScope make_scope) {
  cls.def("__enter__",
          [name, make_scope](Held& held) -> Held& {
            if (held.scope) throw std::invalid_argument(name + ": already entered");
            held.scope = make_scope(held);
            return held;
          },
          py::return_value_policy::reference)
      .def("__exit__", [](Held& held, const py::object&, const py::object&, const py::object&) {
        held.scope.reset();
        return false;
      });
}

}  // namespace

void bind_cancel(py::module_& m) {
  py::register_exception<Cancelled>(m, "Cancelled");
  py::class_<PyCancelFlag> cancel_flag(m, "CancelFlag",
                                       "Stops long native work early: inside `with flag:`, the drawing's tile loops "
                                       "and the painterly, mosaic and stipple planners raise Cancelled once "
                                       "flag.cancel() was called (from any thread).");
  cancel_flag.def(py::init<>())
      .def("cancel", [](PyCancelFlag& f) { f.flag.cancel(); })
      .def_property_readonly("cancelled", [](const PyCancelFlag& f) { return cancelled(&f.flag); });
  def_with_block(cancel_flag, "CancelFlag", [](PyCancelFlag& f) { return std::make_unique<CancelScope>(&f.flag); });

  py::class_<PyThreadLimit> thread_limit(m, "ThreadLimit",
                                         "Caps the threads of native calls made inside `with ThreadLimit(n):` on this "
                                         "thread: a call given threads=0 (all cores) uses at most n; an explicit count "
                                         "is taken as asked. Results never depend on it, only the speed.");
  // Checked here too, so that a bad limit is refused where it is written, not at `with`.
  thread_limit.def(py::init([](int limit) { return PyThreadLimit{checked_thread_limit(limit), nullptr}; }), py::arg("limit"))
      .def_property_readonly("limit", [](const PyThreadLimit& t) { return t.limit; });
  def_with_block(thread_limit, "ThreadLimit",
                 [](PyThreadLimit& t) { return std::make_unique<ThreadLimitScope>(t.limit); });
  m.def("threads_for", &threads_for, py::arg("threads") = 0,
        "The threads a native call given `threads` works on here: threads itself when > 0, for 0 all cores within "
        "the current ThreadLimit.");
}

}  // namespace livecanvas::python
