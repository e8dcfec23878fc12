#pragma once
// The module's parts, one per area; module.cpp calls each once.
#include <pybind11/pybind11.h>

namespace livecanvas::python {

void bind_mesh(pybind11::module_& m);       // regions: validate, area, mesh, booleans, tracing
void bind_deform(pybind11::module_& m);     // Deformer
void bind_particles(pybind11::module_& m);  // particles on a mesh and their mapping
void bind_planning(pybind11::module_& m);   // stroke, tile and stipple planning on images
void bind_raster(pybind11::module_& m);     // drawing into frames, compositing, textures
void bind_host(pybind11::module_& m);       // the host process's memory
void bind_scissors(pybind11::module_& m);   // intelligent scissors: features, live search, maps, loops
void bind_cancel(pybind11::module_& m);     // the calling thread's scopes: CancelFlag, Cancelled, ThreadLimit

}  // namespace livecanvas::python
