#include "converters.h"

#include <limits>
#include <string>

namespace livecanvas::python {

Frame frame_of(FrameArray& frame) {
  if (frame.ndim() != 3 || frame.shape(2) != 4) throw std::invalid_argument("frame must be a float32 array (H, W, 4)");
  Frame f;
  f.height = static_cast<int>(frame.shape(0));
  f.width = static_cast<int>(frame.shape(1));
  f.rgba = frame.mutable_data();
  return f;
}

Region to_region(const py::sequence& loops) {
  Region region;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(loops[i]);
    if (!a || a.ndim() != 2 || a.shape(1) != 2) {
      throw std::invalid_argument("loop " + std::to_string(i) + " must be an array of shape (P, 2)");
    }
    region.push_back(Eigen::Map<const Points2>(a.data(), a.shape(0), 2));
  }
  return region;
}

py::list to_list(const Region& region) {
  py::list out;
  for (const Loop& loop : region) out.append(py::cast(Points2(loop)));
  return out;
}

void check_image(const Image& image, const char* what) {
  if (image.ndim() != 3 || image.shape(2) != 4) throw std::invalid_argument(std::string(what) + " must be an array (H, W, 4)");
}

const float* optional_mask(const py::object& mask, const Image& image, Image& keep) {
  if (mask.is_none()) return nullptr;
  keep = Image::ensure(mask);
  if (!keep || keep.ndim() != 2 || keep.shape(0) != image.shape(0) || keep.shape(1) != image.shape(1))
    throw std::invalid_argument("mask must be an array (H, W) the size of the image");
  return keep.data();
}

std::string name_choices(const char* const* names, std::size_t count) {
  std::string out;
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) out += i + 1 == count ? " or " : ", ";
    out += names[i];
  }
  return out;
}

py::dict particles_to_dict(Particles p) {
  py::dict d;
  d["triangle"] = py::cast(Eigen::VectorXi(std::move(p.triangle)));
  d["barycentric"] = py::cast(std::move(p.barycentric));
  d["random"] = py::cast(std::move(p.random));
  return d;
}

void require_particle_arrays(const py::dict& d, std::initializer_list<const char*> keys) {
  for (const char* key : keys)
    if (!d.contains(key)) throw std::invalid_argument(std::string("particles need a '") + key + "' array");
}

Particles particles_from_dict(const py::dict& d) {
  require_particle_arrays(d, {"triangle", "barycentric", "random"});
  Particles p;
  p.triangle = d["triangle"].cast<Eigen::VectorXi>();
  p.barycentric = d["barycentric"].cast<Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>();
  p.random = d["random"].cast<Eigen::Matrix<float, Eigen::Dynamic, kAttributeCount, Eigen::RowMajor>>();
  if (p.barycentric.rows() != p.triangle.size() || p.random.rows() != p.triangle.size())
    throw std::invalid_argument("particles: triangle, barycentric and random must have the same length");
  return p;
}

std::vector<int> to_offsets(const py::object& values, const char* what) {
  if (py::isinstance<py::array>(values)) {
    const py::array array = py::reinterpret_borrow<py::array>(values);
    const char kind = array.dtype().kind();
    if (kind != 'i' && kind != 'u')
      throw py::type_error(std::string(what) + " must hold integers, got an array of dtype " + std::string(py::str(array.dtype())));
    if (array.ndim() != 1) throw std::invalid_argument(std::string(what) + " must be 1-D, got " + std::to_string(array.ndim()) + " dimensions");
    const auto wide = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(array);
    if (!wide) throw py::error_already_set();
    const long long* v = wide.data();
    std::vector<int> out(static_cast<std::size_t>(wide.size()));
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (v[i] < std::numeric_limits<int>::min() || v[i] > std::numeric_limits<int>::max())
        throw std::invalid_argument(std::string(what) + "[" + std::to_string(i) + "] = " + std::to_string(v[i]) + " is out of range");
      out[i] = static_cast<int>(v[i]);
    }
    return out;
  }
  try {
    return values.cast<std::vector<int>>();
  } catch (const py::cast_error&) {
    throw py::type_error(std::string(what) + " must be a sequence of integers");
  }
}

}  // namespace livecanvas::python
