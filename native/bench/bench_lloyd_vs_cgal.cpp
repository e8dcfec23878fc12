// Which Lloyd relaxation should meshing use? Ours (true centroids of Voronoi cells kept inside
// the region by Gabriel-protected boundary segments, lloyd_relax_in_region.h) against CGAL's
// lloyd_optimize_mesh_2 on the same boundary and the same starting points, same iteration
// count. Reports time and the mesh's minimum angle for both.
#include "livecanvas/mesh_region.h"
#include "livecanvas/oriented_region.h"
#include "livecanvas/random_points_in_region.h"
#include "livecanvas/resample_loop.h"
#include "livecanvas/triangle_quality.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/lloyd_optimize_mesh_2.h>
#include <benchmark/benchmark.h>

#include <cmath>
#include <deque>

using namespace livecanvas;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;

constexpr int kVertices = 10000;
constexpr int kIterations = 30;

Loop disc(int n) {
  Loop l(n, 2);
  for (int i = 0; i < n; ++i) l.row(i) << 100 * std::cos(2 * M_PI * i / n), 100 * std::sin(2 * M_PI * i / n);
  return l;
}

// Faces inside the boundary: flood fill from the infinite face, flipping at constraints.
void mark_domain(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->set_in_domain(false);
  std::deque<std::pair<Cdt::Face_handle, bool>> queue{{cdt.infinite_face(), false}};
  std::set<Cdt::Face_handle> seen;
  while (!queue.empty()) {
    auto [f, inside] = queue.front();
    queue.pop_front();
    if (!seen.insert(f).second) continue;
    f->set_in_domain(inside);
    for (int i = 0; i < 3; ++i) {
      Cdt::Face_handle n = f->neighbor(i);
      if (!seen.count(n)) queue.emplace_back(n, cdt.is_constrained(Cdt::Edge(f, i)) ? !inside : inside);
    }
  }
}

double cdt_min_angle(const Cdt& cdt) {
  Points2 V(cdt.number_of_vertices(), 2);
  std::map<Cdt::Vertex_handle, int> index;
  int i = 0;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v, ++i) {
    index[v] = i;
    V.row(i) << v->point().x(), v->point().y();
  }
  std::vector<int> flat;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->is_in_domain())
      for (int k = 0; k < 3; ++k) flat.push_back(index[f->vertex(k)]);
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> F(flat.size() / 3, 3);
  for (std::size_t k = 0; k < flat.size(); ++k) F(k / 3, k % 3) = flat[k];
  return min_angle_degrees(V, F);
}

}  // namespace

static void BM_lloyd_ours_10k(benchmark::State& state) {
  MeshRegionSettings s;
  s.vertex_budget = kVertices;
  s.lloyd_iterations = kIterations;
  double angle = 0.0;
  for (auto _ : state) {
    const RegionMesh m = mesh_region({disc(256)}, s);
    angle = m.min_angle_degrees;
  }
  state.counters["min_angle_deg"] = angle;
}
BENCHMARK(BM_lloyd_ours_10k)->Unit(benchmark::kMillisecond);

static void BM_lloyd_cgal_10k(benchmark::State& state) {
  const Region region = oriented_region({disc(256)});
  const double area = region_area(region);
  const double h = std::sqrt(2.0 * area / (std::sqrt(3.0) * kVertices));
  const Loop boundary = resample_loop(region[0], h);
  const Loop interior = random_points_in_region(region, kVertices - boundary.rows(), 0);
  double angle = 0.0;
  for (auto _ : state) {
    Cdt cdt;
    std::vector<Cdt::Vertex_handle> b;
    for (Eigen::Index i = 0; i < boundary.rows(); ++i) b.push_back(cdt.insert(K::Point_2(boundary(i, 0), boundary(i, 1))));
    for (std::size_t i = 0; i < b.size(); ++i) cdt.insert_constraint(b[i], b[(i + 1) % b.size()]);
    std::vector<K::Point_2> pts;
    for (Eigen::Index i = 0; i < interior.rows(); ++i) pts.emplace_back(interior(i, 0), interior(i, 1));
    cdt.insert(pts.begin(), pts.end());
    mark_domain(cdt);
    CGAL::lloyd_optimize_mesh_2(cdt, CGAL::parameters::max_iteration_number = kIterations);
    angle = cdt_min_angle(cdt);
  }
  state.counters["min_angle_deg"] = angle;
}
BENCHMARK(BM_lloyd_cgal_10k)->Unit(benchmark::kMillisecond);
