#pragma once
// What the bind_*.cpp files share: the array types that cross the boundary and the
// conversions between Python objects and the library's types, each written once so that every
// function accepts the same inputs and words its errors the same way. Internal to the module.
//
// Every bind_*.cpp includes this first, so that all of them see the same pybind11 type
// casters (Eigen, numpy, STL): a type converted one way in one file and another way elsewhere
// would break the one-definition rule.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "livecanvas/composite_faces.h"
#include "livecanvas/particles.h"
#include "livecanvas/points.h"
#include "livecanvas/region.h"

#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace livecanvas::python {

namespace py = pybind11;

using Tris = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Colors = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;
// A (H, W, 4) float32 image as a C-contiguous array (a copy only when it is not one already).
using Image = py::array_t<float, py::array::c_style | py::array::forcecast>;
// A frame drawn into in place: never a copy, so the caller's array is what changes.
using FrameArray = py::array_t<float, py::array::c_style>;

// The Frame view of a (H, W, 4) float32 array, which must outlive it.
Frame frame_of(FrameArray& frame);

// Offsets such as draw_strokes' `first`: a 1-D integer numpy array is copied in one pass
// (pybind11's list conversion makes a Python int of every element: 1.4 ms for 18k offsets);
// any other sequence of ints as pybind11 converts it. Values outside int become ValueError,
// anything not integers TypeError; `what` names the argument.
std::vector<int> to_offsets(const py::object& values, const char* what);

// Accepts any sequence of (P, 2) array-likes; shape errors become ValueError.
Region to_region(const py::sequence& loops);
py::list to_list(const Region& region);

// Throws unless image is (H, W, 4); `what` names it in the message.
void check_image(const Image& image, const char* what);
// The optional (H, W) mask of an image as a pointer (null for None), kept alive by `keep`.
const float* optional_mask(const py::object& mask, const Image& image, Image& keep);

// Enum values by their Python names, e.g. {{"UNION", BooleanOperation::Union}, ...}.
template <class E>
struct EnumName {
  const char* name;
  E value;
};

// "A, B or C": the names of a table, for error messages.
std::string name_choices(const char* const* names, std::size_t count);

// The value named `name`; otherwise ValueError "<what> must be A, B or C, not '<name>'".
template <class E>
E enum_from_name(const std::string& name, const char* what, std::initializer_list<EnumName<E>> table) {
  const char* names[16];
  std::size_t count = 0;
  for (const EnumName<E>& entry : table) {
    if (name == entry.name) return entry.value;
    if (count < 16) names[count++] = entry.name;
  }
  throw std::invalid_argument(std::string(what) + " must be " + name_choices(names, count) + ", not '" + name + "'");
}

// Particles cross the boundary as a dict of arrays, so Python can cache, slice and pickle them.
py::dict particles_to_dict(Particles p);
Particles particles_from_dict(const py::dict& d);
// Throws unless the dict has every one of these keys.
void require_particle_arrays(const py::dict& d, std::initializer_list<const char*> keys);

}  // namespace livecanvas::python
