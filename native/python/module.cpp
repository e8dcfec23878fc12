// pybind11 bindings only: numpy in, numpy out, the GIL released around the work, C++
// std::invalid_argument → Python ValueError with the library's message.
#include "bind.h"

PYBIND11_MODULE(livecanvas_native, m) {
  using namespace livecanvas::python;
  bind_cancel(m);
  bind_deform(m);
  bind_host(m);
  bind_particles(m);
  bind_planning(m);
  bind_raster(m);
  bind_scissors(m);
  m.doc() = "LiveCanvas native library: region meshing, region booleans, tracing, rendering";
  m.attr("__version__") = LIVECANVAS_VERSION;
  bind_mesh(m);
}
