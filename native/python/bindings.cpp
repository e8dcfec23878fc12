// pybind11 bindings only: numpy in, numpy out, the GIL released around the work, C++
// std::invalid_argument → Python ValueError with the library's message.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "livecanvas/composite_faces.h"
#include "livecanvas/deformer.h"
#include "livecanvas/draw_dots.h"
#include "livecanvas/draw_lines.h"
#include "livecanvas/draw_stamps.h"
#include "livecanvas/draw_strokes.h"
#include "livecanvas_host/keep_freed_memory.h"
#include "livecanvas/composite_over.h"
#include "livecanvas/load_texture.h"
#include "livecanvas/mosaic_tiles.h"
#include "livecanvas/painterly_strokes.h"
#include "livecanvas/mesh_region.h"
#include "livecanvas/oriented_region.h"
#include "livecanvas/particles.h"
#include "livecanvas/region_boolean.h"
#include "livecanvas/trace_alpha_contours.h"
#include "livecanvas/validate_region.h"
#include "livecanvas/weighted_voronoi_stipples.h"

namespace py = pybind11;
using namespace livecanvas;

namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using Tris = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

// Accepts any sequence of (P, 2) array-likes; shape errors become ValueError.
Region to_region(const py::sequence& loops) {
  Region region;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(loops[i]);
    if (!a || a.ndim() != 2 || a.shape(1) != 2) {
      throw std::invalid_argument("loop " + std::to_string(i) + " must be an array of shape (P, 2)");
    }
    region.push_back(Eigen::Map<const Points>(a.data(), a.shape(0), 2));
  }
  return region;
}

py::list to_list(const Region& region) {
  py::list out;
  for (const Loop& loop : region) out.append(py::cast(Points(loop)));
  return out;
}

BooleanOperation to_operation(const std::string& name) {
  if (name == "UNION") return BooleanOperation::Union;
  if (name == "INTERSECTION") return BooleanOperation::Intersection;
  if (name == "DIFFERENCE") return BooleanOperation::Difference;
  throw std::invalid_argument("operation must be UNION, INTERSECTION or DIFFERENCE, not '" + name + "'");
}

DeformerKind to_kind(const std::string& name) {
  if (name == "ARAP") return DeformerKind::Arap;
  if (name == "TPS") return DeformerKind::Tps;
  if (name == "FEATURE") return DeformerKind::Feature;
  throw std::invalid_argument("deformer must be ARAP, TPS or FEATURE, not '" + name + "'");
}

HandleSets to_handles(const py::sequence& handles) {
  HandleSets out;
  for (std::size_t h = 0; h < handles.size(); ++h) {
    auto a = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(handles[h]);
    if (!a || a.ndim() != 1) throw std::invalid_argument("handle " + std::to_string(h) + " must be a 1D array of vertex indices");
    out.emplace_back(a.data(), a.data() + a.shape(0));
  }
  return out;
}

}  // namespace

namespace {

void bind_deformer(py::module_& m) {
  py::class_<DeformerData, std::shared_ptr<DeformerData>>(m, "Deformer",
      "One of the thesis's mesh deformers (ARAP, TPS, FEATURE), precomputed for a rest mesh and a set of handles.")
      .def(py::init([](const std::string& kind, const Points& vertices, const Tris& triangles, const py::sequence& handles,
                       double tps_regularization, double feature_a, double feature_b, double feature_p,
                       bool feature_uniform_scale, const std::vector<std::pair<int, int>>& feature_lines) {
             const DeformerKind k = to_kind(kind);
             const HandleSets h = to_handles(handles);
             DeformerSettings s;
             s.tps_regularization = tps_regularization;
             s.feature.a = feature_a;
             s.feature.b = feature_b;
             s.feature.p = feature_p;
             s.feature.uniform_scale = feature_uniform_scale;
             s.feature_lines = feature_lines;
             auto data = std::make_shared<DeformerData>();
             py::gil_scoped_release release;
             deformer_precompute(k, vertices, triangles, h, s, *data);
             return data;
           }),
           py::arg("kind"), py::arg("vertices"), py::arg("triangles"), py::arg("handles"),
           py::arg("tps_regularization") = 0.0, py::arg("feature_a") = 0.05, py::arg("feature_b") = 2.0,
           py::arg("feature_p") = 0.5, py::arg("feature_uniform_scale") = false,
           py::arg("feature_lines") = std::vector<std::pair<int, int>>{})
      .def("solve", [](const DeformerData& d, const Points& targets) {
             Points U;
             {
               py::gil_scoped_release release;
               deformer_solve(d, targets, U);
             }
             return U;
           }, py::arg("targets"), "Deformed (V, 2) vertices from (C, 2) targets of the handle vertices, handle by handle.")
      .def("solve_transforms", [](const DeformerData& d, py::array_t<double, py::array::c_style | py::array::forcecast> t,
                                  py::object out) -> py::object {
             if (t.ndim() != 3 || t.shape(1) != 2 || t.shape(2) != 3) throw std::invalid_argument("transforms must have shape (H, 2, 3)");
             const HandleTransforms T = Eigen::Map<const HandleTransforms>(t.data(), 2 * t.shape(0), 3);
             if (out.is_none()) {
               Points U;
               {
                 py::gil_scoped_release release;
                 deformer_solve_transforms(d, T, U);
               }
               return py::cast(std::move(U));
             }
             // The per-frame path: x and y straight into the caller's float32 (V, 3) positions,
             // ready for foreach_set, with no fresh arrays (see SolveScratch in arap.cpp).
             auto a = py::array_t<float, py::array::c_style>::ensure(out);  // a copy unless out fits as it is
             if (!a || a.ptr() != out.ptr() || a.ndim() != 2 || a.shape(1) != 3 ||
                 a.shape(0) != d.rest.rows() || !a.writeable())
               throw std::invalid_argument("out must be a writable C-contiguous float32 array of shape (" +
                                           std::to_string(d.rest.rows()) + ", 3)");
             float* dst = a.mutable_data();
             {
               py::gil_scoped_release release;
               thread_local Points U;
               deformer_solve_transforms(d, T, U);
               for (Eigen::Index i = 0; i < U.rows(); ++i) {
                 dst[3 * i] = static_cast<float>(U(i, 0));
                 dst[3 * i + 1] = static_cast<float>(U(i, 1));
               }
             }
             return out;
           }, py::arg("transforms"), py::arg("out") = py::none(),
           "Deformed vertices from each handle's 2x3 affine map rest → now, shape (H, 2, 3): a new (V, 2) float64 "
           "array, or with out= x and y written into a float32 (V, 3) array (z left alone), which is returned.")
      .def_property_readonly("vertex_count", [](const DeformerData& d) { return d.rest.rows(); })
      .def_property_readonly("handle_count", [](const DeformerData& d) { return d.layout.first.size() - 1; })
      .def_property_readonly("constrained", [](const DeformerData& d) { return d.layout.constrained; })
      .def_property_readonly("skipped_degenerate", [](const DeformerData& d) { return d.arap.skipped_degenerate; })
      .def_property_readonly("feature_lines", [](const DeformerData& d) { return d.feature_pairs; });
}


// Particles cross the boundary as a dict of arrays, so Python can cache, slice and pickle them.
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

void bind_particles(py::module_& m) {
  m.def("particles", [](const std::string& kind, const Points& vertices, const Tris& triangles, std::int64_t count,
                        std::uint64_t seed) {
          Particles p;
          {
            py::gil_scoped_release release;
            if (kind == "UNIFORM") p = uniform_particles(vertices, triangles, count, seed);
            else if (kind == "BLUE_NOISE") p = blue_noise_particles(vertices, triangles, count, seed);
            else throw std::invalid_argument("particle distribution must be UNIFORM or BLUE_NOISE, not '" + kind + "'");
          }
          return particles_to_dict(std::move(p));
        },
        py::arg("kind"), py::arg("vertices"), py::arg("triangles"), py::arg("count"), py::arg("seed"),
        "Particles on a rest mesh: {'triangle': (P,) int32, 'barycentric': (P, 3), 'random': (P, 5) float32}.");
  m.def("select_by_tone", [](const py::dict& particles, const Eigen::VectorXf& darkness, double coverage) {
          const Particles p = particles_from_dict(particles);
          Particles kept;
          {
            py::gil_scoped_release release;
            kept = select_by_tone(p, darkness, coverage);
          }
          return particles_to_dict(std::move(kept));
        },
        py::arg("particles"), py::arg("darkness"), py::arg("coverage"),
        "The particles kept so that dot coverage follows darkness (0..1), overlap accounted for.");
  m.def("locate_particles", [](const Points& layout, const Tris& triangles, const Points& points, std::uint64_t seed) {
          Particles p;
          Eigen::VectorXi source;
          {
            py::gil_scoped_release release;
            p = locate_particles(layout, triangles, points, seed, &source);
          }
          py::dict d = particles_to_dict(std::move(p));
          d["source"] = py::cast(std::move(source));
          return d;
        },
        py::arg("layout"), py::arg("triangles"), py::arg("points"), py::arg("seed"),
        "Particles at points of a 2D layout of the mesh (per-vertex UVs, say); points outside are dropped; "
        "'source' gives the index of the point each particle came from.");
  m.def("map_particles", [](const Points& vertices, const Tris& triangles, const py::dict& particles, py::object indices) {
          Points out;
          if (indices.is_none()) {
            const Particles p = particles_from_dict(particles);
            py::gil_scoped_release release;
            map_particles(vertices, triangles, p, out);
            return out;
          }
          // Some particles, in the order given: read from the dict's arrays in place (a frame
          // maps its visible particles in draw order without gathering them first).
          require_particle_arrays(particles, {"triangle", "barycentric"});
          using Bary = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
          const auto tri = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(particles["triangle"]);
          const auto bary = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(particles["barycentric"]);
          const auto idx = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(indices);
          if (!tri || tri.ndim() != 1) throw std::invalid_argument("particles' 'triangle' must be a 1-D integer array");
          if (!bary || bary.ndim() != 2 || bary.shape(1) != 3)
            throw std::invalid_argument("particles' 'barycentric' must have shape (P, 3)");
          if (!idx || idx.ndim() != 1) throw std::invalid_argument("indices must be a 1-D integer array");
          const Eigen::Map<const Eigen::VectorXi> t(tri.data(), tri.shape(0));
          const Eigen::Map<const Bary> b(bary.data(), bary.shape(0), 3);
          const Eigen::Map<const Eigen::VectorXi> k(idx.data(), idx.shape(0));
          py::gil_scoped_release release;
          map_particle_subset(vertices, triangles, t, b, k, out);
          return out;
        },
        py::arg("vertices"), py::arg("triangles"), py::arg("particles"), py::arg("indices") = py::none(),
        "(P, 2) positions of the particles on the mesh with these vertex positions; with indices, (K, 2) of "
        "the particles at those indices, in that order.");
  m.def("triangle_jacobians", [](const Points& rest, const Points& deformed, const Tris& triangles) {
          py::gil_scoped_release release;
          return triangle_jacobians(rest, deformed, triangles);
        },
        py::arg("rest"), py::arg("deformed"), py::arg("triangles"),
        "(F, 4) linear part (a00, a01, a10, a11) of each triangle's map rest → deformed.");
}


using Colors = Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>;

Frame frame_of(py::array_t<float, py::array::c_style>& frame) {
  if (frame.ndim() != 3 || frame.shape(2) != 4) throw std::invalid_argument("frame must be a float32 array (H, W, 4)");
  Frame f;
  f.height = static_cast<int>(frame.shape(0));
  f.width = static_cast<int>(frame.shape(1));
  f.rgba = frame.mutable_data();
  return f;
}

void bind_styles(py::module_& m) {
  m.def("draw_dots",
        [](py::array_t<float, py::array::c_style> frame, const Points& centers, const Eigen::VectorXd& radii,
           const Colors& colors, int threads) {
          Frame f = frame_of(frame);
          DrawSettings s;
          s.threads = threads;
          py::gil_scoped_release release;
          draw_dots(centers, radii, colors, s, f);
        },
        py::arg("frame"), py::arg("centers"), py::arg("radii"), py::arg("colors"), py::arg("threads") = 0,
        "DOTS style: antialiased discs (exact area coverage) composited in order over a premultiplied RGBA frame "
        "(H, W, 4) float32, row 0 at the bottom; pixels; bit-identical for any thread count (0 = all cores).");
  m.def("draw_lines",
        [](py::array_t<float, py::array::c_style> frame, const Points& a, const Points& b, const Eigen::VectorXd& widths,
           const Colors& colors, int threads) {
          Frame f = frame_of(frame);
          DrawSettings s;
          s.threads = threads;
          py::gil_scoped_release release;
          draw_lines(a, b, widths, colors, s, f);
        },
        py::arg("frame"), py::arg("a"), py::arg("b"), py::arg("widths"), py::arg("colors"), py::arg("threads") = 0,
        "MESH style: antialiased butt-capped lines a[i] → b[i] composited in order over the frame.");
  m.def("weighted_voronoi_stipples",
        [](py::array_t<float, py::array::c_style | py::array::forcecast> density, int count, int iterations,
           std::uint64_t seed) {
          if (density.ndim() != 2) throw std::invalid_argument("density must be a 2D float32 array (H, W)");
          StippleSettings s;
          s.iterations = iterations;
          s.seed = seed;
          StippleResult r;
          {
            py::gil_scoped_release release;
            r = weighted_voronoi_stipples(density.data(), static_cast<int>(density.shape(1)),
                                          static_cast<int>(density.shape(0)), count, s);
          }
          py::dict d;
          d["points"] = py::cast(std::move(r.points));
          d["mass"] = py::cast(std::move(r.mass));
          d["energy"] = py::cast(r.energy);
          d["iterations_run"] = r.iterations_run;
          return d;
        },
        py::arg("density"), py::arg("count"), py::arg("iterations") = 30, py::arg("seed") = 1,
        "Weighted Voronoi stippling (Secord 2002) of a darkness image (H, W), row 0 at the bottom: "
        "{'points': (N, 2) px, 'mass': (N,), 'energy': [per iteration], 'iterations_run'}.");
}


// A (H, W, 4) float32 image as a C-contiguous array (a copy only when it is not one already).
using Image = py::array_t<float, py::array::c_style | py::array::forcecast>;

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

py::array_t<float> texture_array(const Texture& t) {
  py::array_t<float> out({t.height, t.width, 4});
  std::copy(t.rgba.begin(), t.rgba.end(), out.mutable_data());
  return out;
}

struct TextureSet {
  std::vector<MipTexture> textures;
};

void bind_strokes(py::module_& m) {
  m.def("load_texture", [](const std::string& path) {
          Texture t;
          {
            py::gil_scoped_release release;
            t = load_texture(path);
          }
          return texture_array(t);
        },
        py::arg("path"), "A texture file read with OpenImageIO: (H, W, 4) float32 premultiplied linear RGBA, row 0 "
                         "at the bottom (8- and 16-bit files are decoded from sRGB).");
  py::class_<TextureSet, std::shared_ptr<TextureSet>>(m, "TextureSet", "Textures with their mipmaps, for draw_stamps.")
      .def(py::init([](const std::vector<Image>& images) {
             auto set = std::make_shared<TextureSet>();
             for (const Image& image : images) {
               check_image(image, "a texture");
               set->textures.push_back(build_mipmaps(texture_from_pixels(
                   image.data(), static_cast<int>(image.shape(1)), static_cast<int>(image.shape(0)), true)));
             }
             return set;
           }),
           py::arg("images"), "From (H, W, 4) float32 premultiplied linear RGBA images, row 0 at the bottom.")
      .def("__len__", [](const TextureSet& s) { return s.textures.size(); });
  m.def("draw_stamps",
        [](py::array_t<float, py::array::c_style> frame, const Points& centers,
           const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>& axes, const Colors& colors,
           const Eigen::VectorXi& texture_index, const TextureSet& textures, int threads) {
          Frame f = frame_of(frame);
          DrawSettings s;
          s.threads = threads;
          py::gil_scoped_release release;
          draw_stamps(centers, axes, colors, texture_index, textures.textures, s, f);
        },
        py::arg("frame"), py::arg("centers"), py::arg("axes"), py::arg("colors"), py::arg("texture_index"),
        py::arg("textures"), py::arg("threads") = 0,
        "BRUSH-type stamps: stamp i covers centers[i] + s·u + t·v (axes[i] = ux, uy, vx, vy; s, t in [-1/2, 1/2]), "
        "textured (bilinear, mipmapped) and tinted by colors[i], composited in order.");
  m.def("composite_over",
        [](py::array_t<float, py::array::c_style> dst, py::array_t<float, py::array::c_style> src, int threads) {
          Frame d = frame_of(dst), s = frame_of(src);
          py::gil_scoped_release release;
          composite_over(d, s, threads);
        },
        py::arg("dst"), py::arg("src"), py::arg("threads") = 0, "dst = src over dst, premultiplied RGBA frames.");
  m.def("draw_strokes",
        [](py::array_t<float, py::array::c_style> frame, const Points& points, const Eigen::VectorXd& widths,
           const std::vector<int>& first, const Colors& colors, int threads) {
          Frame f = frame_of(frame);
          Strokes strokes;
          strokes.points = points;
          strokes.widths = widths;
          strokes.first = first;
          strokes.colors = colors;
          DrawSettings s;
          s.threads = threads;
          py::gil_scoped_release release;
          draw_strokes(strokes, s, f);
        },
        py::arg("frame"), py::arg("points"), py::arg("widths"), py::arg("first"), py::arg("colors"),
        py::arg("threads") = 0,
        "Polyline strokes (stroke k = points[first[k]:first[k+1]], width per point), each the union of its "
        "round-capped segments, composited in order.");
  m.def("painterly_strokes",
        [](const Image& reference, const py::object& mask, const std::vector<double>& brush_radii, double threshold,
           double blur_factor, double grid_factor, int min_length, int max_length, double curvature_filter,
           std::uint64_t seed) {
          check_image(reference, "the reference");
          Image mask_array;
          const float* m = optional_mask(mask, reference, mask_array);
          PainterlySettings s;
          s.brush_radii = brush_radii;
          s.threshold = threshold;
          s.blur_factor = blur_factor;
          s.grid_factor = grid_factor;
          s.min_length = min_length;
          s.max_length = max_length;
          s.curvature_filter = curvature_filter;
          s.seed = seed;
          PainterlyStrokes r;
          {
            py::gil_scoped_release release;
            r = painterly_strokes(reference.data(), static_cast<int>(reference.shape(1)),
                                  static_cast<int>(reference.shape(0)), m, s);
          }
          py::dict d;
          d["points"] = py::cast(std::move(r.points));
          d["first"] = py::cast(r.first);
          d["radius"] = py::cast(std::move(r.radius));
          d["colors"] = py::cast(std::move(r.colors));
          d["layer"] = py::cast(r.layer);
          return d;
        },
        py::arg("reference"), py::arg("mask") = py::none(), py::arg("brush_radii") = std::vector<double>{8, 4, 2},
        py::arg("threshold") = 0.1, py::arg("blur_factor") = 1.0, py::arg("grid_factor") = 1.0,
        py::arg("min_length") = 4, py::arg("max_length") = 16, py::arg("curvature_filter") = 1.0, py::arg("seed") = 1,
        "Hertzmann 1998 curved-stroke planning on a reference (H, W, 4) (straight linear RGBA, row 0 at the bottom): "
        "{'points', 'first', 'radius', 'colors', 'layer'}, px.");
  m.def("smooth_stroke", [](const Points& controls, int samples) { return smooth_stroke(controls, samples); },
        py::arg("controls"), py::arg("samples_per_segment"), "Catmull–Rom resampling through a stroke's control points.");
  m.def("mosaic_tiles",
        [](const Image& reference, const py::object& mask, double tile_size, int iterations, double edge_threshold,
           std::uint64_t seed) {
          check_image(reference, "the reference");
          Image mask_array;
          const float* m = optional_mask(mask, reference, mask_array);
          MosaicSettings s;
          s.tile_size = tile_size;
          s.iterations = iterations;
          s.edge_threshold = edge_threshold;
          s.seed = seed;
          MosaicTiles r;
          {
            py::gil_scoped_release release;
            r = mosaic_tiles(reference.data(), static_cast<int>(reference.shape(1)), static_cast<int>(reference.shape(0)),
                             m, s);
          }
          py::dict d;
          d["centers"] = py::cast(std::move(r.centers));
          d["angles"] = py::cast(std::move(r.angles));
          d["colors"] = py::cast(std::move(r.colors));
          d["energy"] = py::cast(r.energy);
          return d;
        },
        py::arg("reference"), py::arg("mask") = py::none(), py::arg("tile_size") = 8.0, py::arg("iterations") = 20,
        py::arg("edge_threshold") = 0.1, py::arg("seed") = 1,
        "Hausner 2001 mosaic tiles on a reference (H, W, 4): {'centers' (N, 2) px, 'angles' (N,), 'colors', 'energy'}.");
}

// The host allocator's state as the add-on shows it (keep_freed_memory.h).
py::dict freed_memory_dict(const FreedMemoryState& state) {
  py::dict d;
  d["active"] = state.active;
  d["arenas"] = state.arenas;
  d["allocator"] = state.allocator;
  d["detail"] = state.detail;
  return d;
}

void bind_host_memory(py::module_& m) {
  m.def("keep_freed_memory", [] { return freed_memory_dict(keep_freed_memory()); },
        "Keep the process's freed memory (jemalloc's arenas) for reuse instead of handing it back to the OS, so that "
        "frame-sized buffers come back without page faults; takes in arenas started since the last call. Returns "
        "{active, arenas, allocator, detail}; changes nothing (active False, detail says why) where the allocator "
        "is not jemalloc 5.");
  m.def("release_freed_memory", [] { return freed_memory_dict(release_freed_memory()); },
        "Undo keep_freed_memory and hand the kept pages back to the OS now.");
  m.def("freed_memory_state", [] { return freed_memory_dict(freed_memory_state()); },
        "The state keep_freed_memory / release_freed_memory left, changing nothing.");
  m.def("release_thread_buffers", [] {
        release_kept_stamps();
        release_kept_segments();
      }, "Give back the buffers the calling thread keeps between frames (prepared stamps, stroke segments).");
}

}  // namespace

PYBIND11_MODULE(livecanvas_native, m) {
  bind_deformer(m);
  bind_host_memory(m);
  bind_particles(m);
  bind_styles(m);
  bind_strokes(m);
  m.doc() = "LiveCanvas native library: region meshing, region booleans, tracing, rendering";
  m.attr("__version__") = "0.1.0";

  m.def("validate_region", [](const py::sequence& loops) {
        const Region r = to_region(loops);
        py::gil_scoped_release release;
        validate_region(r);
      }, py::arg("loops"), "Raises ValueError describing the first problem of a region.");

  m.def("region_area", [](const py::sequence& loops) {
        const Region r = to_region(loops);
        py::gil_scoped_release release;
        validate_region(r);
        return region_area(r);
      }, py::arg("loops"), "Area enclosed by a valid region (nested loops are holes).");

  m.def("mesh_region",
        [](const py::sequence& loops, double density, std::int64_t vertex_budget, int lloyd_iterations,
           std::uint64_t seed, double edge_length, bool repair, const std::string& boundary) {
          const Region r = to_region(loops);
          MeshRegionSettings s;
          s.density = density;
          s.vertex_budget = vertex_budget;
          s.lloyd_iterations = lloyd_iterations;
          s.seed = seed;
          s.edge_length = edge_length;
          s.repair = repair;
          if (boundary == "EXACT") s.boundary = BoundaryMode::Exact;
          else if (boundary == "UNIFORM") s.boundary = BoundaryMode::Uniform;
          else throw std::invalid_argument("boundary must be EXACT or UNIFORM, not '" + boundary + "'");
          RegionMesh mesh;
          {
            py::gil_scoped_release release;
            mesh = mesh_region(r, s);
          }
          py::dict out;
          out["vertices"] = py::cast(mesh.vertices);
          out["triangles"] = py::cast(mesh.triangles);
          out["boundary_vertex_count"] = mesh.boundary_vertex_count;
          out["region_area"] = mesh.region_area;
          out["mesh_area"] = mesh.mesh_area;
          out["min_angle_degrees"] = mesh.min_angle_degrees;
          out["lloyd_energy"] = mesh.lloyd_energy;
          out["lloyd_iterations_run"] = mesh.lloyd_iterations_run;
          return out;
        },
        py::arg("loops"), py::arg("density") = 0.0, py::arg("vertex_budget") = 0,
        py::arg("lloyd_iterations") = 30, py::arg("seed") = 0, py::arg("edge_length") = 0.0,
        py::arg("repair") = false, py::arg("boundary") = "EXACT",
        "Thesis Algorithm 4: a triangle mesh of the region. Returns a dict with vertices (V, 2), "
        "triangles (F, 3), boundary_vertex_count, region_area, mesh_area, min_angle_degrees, "
        "lloyd_energy, lloyd_iterations_run.");

  m.def("region_boolean",
        [](const py::sequence& a, const py::sequence& b, const std::string& operation) {
          const Region ra = to_region(a), rb = to_region(b);
          const BooleanOperation op = to_operation(operation);
          Region out;
          {
            py::gil_scoped_release release;
            out = region_boolean(ra, rb, op);
          }
          return to_list(out);
        },
        py::arg("a"), py::arg("b"), py::arg("operation"),
        "UNION, INTERSECTION or DIFFERENCE of two regions, exactly; returns the result's loops.");

  m.def("trace_alpha_contours",
        [](py::array_t<float, py::array::c_style | py::array::forcecast> alpha, float threshold, double tolerance,
           double min_area) {
          if (alpha.ndim() != 2) throw std::invalid_argument("alpha must be a 2D array (H, W)");
          if (!(min_area >= 0.0)) throw std::invalid_argument("min_area must be >= 0");
          const AlphaImage image = Eigen::Map<const AlphaImage>(alpha.data(), alpha.shape(0), alpha.shape(1));
          Region kept;
          {
            py::gil_scoped_release release;
            for (const Loop& loop : trace_alpha_contours(image, threshold)) {
              Loop simple = simplify_loop(loop, tolerance);
              if (simple.rows() >= 3 && std::abs(signed_area(simple)) > min_area) kept.push_back(std::move(simple));
            }
          }
          return to_list(kept);
        },
        py::arg("alpha"), py::arg("threshold") = 0.5f, py::arg("tolerance") = 0.5, py::arg("min_area") = 4.0,
        "Outline loops (pixel units) of the pixels with alpha >= threshold, simplified by "
        "Douglas-Peucker within tolerance px; loops enclosing min_area px² or less are dropped.");

  m.def("composite_faces",
        [](py::array_t<float, py::array::c_style> frame, const Points& vertices, const Tris& triangles,
           const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors, int samples_per_axis) {
          if (frame.ndim() != 3 || frame.shape(2) != 4) throw std::invalid_argument("frame must be a float32 array (H, W, 4)");
          Frame f;
          f.height = static_cast<int>(frame.shape(0));
          f.width = static_cast<int>(frame.shape(1));
          f.rgba = frame.mutable_data();
          py::gil_scoped_release release;
          composite_faces(vertices, triangles, colors, samples_per_axis, f);
        },
        py::arg("frame"), py::arg("vertices"), py::arg("triangles"), py::arg("colors"),
        py::arg("samples_per_axis") = 4,
        "FACES style: composite flat-filled, antialiased triangles over a premultiplied RGBA "
        "frame (H, W, 4) float32, row 0 at the bottom; vertices in pixels.");
}
