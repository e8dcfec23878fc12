#include "bind.h"
#include "converters.h"

#include "livecanvas/carried_stamps.h"
#include "livecanvas/particles.h"

namespace livecanvas::python {

namespace {

enum class ParticleDistribution { Uniform, BlueNoise };

}  // namespace

void bind_particles(py::module_& m) {
  m.def("particles", [](const std::string& kind, const Points2& vertices, const Tris& triangles, std::int64_t count,
                        std::uint64_t seed) {
          const ParticleDistribution distribution = enum_from_name<ParticleDistribution>(
              kind, "particle distribution",
              {{"UNIFORM", ParticleDistribution::Uniform}, {"BLUE_NOISE", ParticleDistribution::BlueNoise}});
          Particles p;
          {
            py::gil_scoped_release release;
            if (distribution == ParticleDistribution::Uniform) p = uniform_particles(vertices, triangles, count, seed);
            else p = blue_noise_particles(vertices, triangles, count, seed);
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
  m.def("locate_particles", [](const Points2& layout, const Tris& triangles, const Points2& points, std::uint64_t seed) {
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
  m.def("locate_points", [](const Points2& layout, const Tris& triangles, const Points2& points, int threads) {
          LocatedPoints located;
          {
            py::gil_scoped_release release;
            located = locate_points(layout, triangles, points, threads);
          }
          py::dict d;
          d["point"] = py::cast(std::move(located.point));
          d["triangle"] = py::cast(std::move(located.triangle));
          d["barycentric"] = py::cast(std::move(located.barycentric));
          return d;
        },
        py::arg("layout"), py::arg("triangles"), py::arg("points"), py::arg("threads") = 0,
        "Where points of a 2D layout of the mesh lie on it, in point order: a dict of 'point' (the index of "
        "each point found inside a triangle), 'triangle' and 'barycentric' (K, 3); on threads (0 = all cores).");
  m.def("map_particles", [](const Points2& vertices, const Tris& triangles, const py::dict& particles, py::object indices) {
          Points2 out;
          // Read from the dict's arrays in place: all of them in order, or some in the order
          // given (a frame maps its visible particles in draw order without gathering them).
          require_particle_arrays(particles, {"triangle", "barycentric"});
          using Bary = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
          const auto tri = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(particles["triangle"]);
          const auto bary = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(particles["barycentric"]);
          if (!tri || tri.ndim() != 1) throw std::invalid_argument("particles' 'triangle' must be a 1-D integer array");
          if (!bary || bary.ndim() != 2 || bary.shape(1) != 3)
            throw std::invalid_argument("particles' 'barycentric' must have shape (P, 3)");
          const Eigen::Map<const Eigen::VectorXi> t(tri.data(), tri.shape(0));
          const Eigen::Map<const Bary> b(bary.data(), bary.shape(0), 3);
          if (indices.is_none()) {
            py::gil_scoped_release release;
            map_particle_arrays(vertices, triangles, t, b, out);
            return out;
          }
          const auto idx = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(indices);
          if (!idx || idx.ndim() != 1) throw std::invalid_argument("indices must be a 1-D integer array");
          const Eigen::Map<const Eigen::VectorXi> k(idx.data(), idx.shape(0));
          py::gil_scoped_release release;
          map_particle_subset(vertices, triangles, t, b, k, out);
          return out;
        },
        py::arg("vertices"), py::arg("triangles"), py::arg("particles"), py::arg("indices") = py::none(),
        "(P, 2) positions of the particles on the mesh with these vertex positions (only their 'triangle' and "
        "'barycentric' arrays are read); with indices, (K, 2) of the particles at those indices, in that order.");
  m.def("carried_stamps",
        [](const Points2& vertices, const Tris& triangles, const StampAxes& jacobians,
           const Eigen::Ref<const Eigen::VectorXi>& triangle, const Eigen::Ref<const Barycentric>& barycentric,
           const Eigen::Ref<const StampAxes>& rest) {
          Points2 centers;
          StampAxes axes;
          {
            py::gil_scoped_release release;
            carried_stamps(vertices, triangles, jacobians, triangle, barycentric, rest, centers, axes);
          }
          return py::make_tuple(std::move(centers), std::move(axes));
        },
        py::arg("vertices"), py::arg("triangles"), py::arg("jacobians"), py::arg("triangle"), py::arg("barycentric"),
        py::arg("rest"),
        "(centers (K, 2), axes (K, 4)) of stamps riding the mesh: each centre the barycentric image of its "
        "particle in vertices, each rest rectangle (cos·length, sin·length, cos·width, sin·width) carried by its "
        "triangle's map (jacobians from triangle_jacobians) to (ux, uy, vx, vy).");
  m.def("triangle_jacobians", [](const Points2& rest, const Points2& deformed, const Tris& triangles) {
          py::gil_scoped_release release;
          return triangle_jacobians(rest, deformed, triangles);
        },
        py::arg("rest"), py::arg("deformed"), py::arg("triangles"),
        "(F, 4) linear part (a00, a01, a10, a11) of each triangle's map rest → deformed.");
}

}  // namespace livecanvas::python
