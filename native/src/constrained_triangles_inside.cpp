#include "constrained_triangles_inside.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <deque>
#include <vector>

namespace livecanvas {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<int, K>;  // nesting level, -1 = unset
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

// Flood fill across unconstrained edges; crossing a constraint increases the nesting level.
void mark_nesting(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::deque<Cdt::Face_handle> next_level{cdt.infinite_face()};
  int level = 0;
  while (!next_level.empty()) {
    std::deque<Cdt::Face_handle> queue;
    queue.swap(next_level);
    while (!queue.empty()) {
      Cdt::Face_handle f = queue.front();
      queue.pop_front();
      if (f->info() != -1) continue;
      f->info() = level;
      for (int i = 0; i < 3; ++i) {
        Cdt::Face_handle n = f->neighbor(i);
        if (n->info() != -1) continue;
        (cdt.is_constrained(Cdt::Edge(f, i)) ? next_level : queue).push_back(n);
      }
    }
    ++level;
  }
}

}  // namespace

Triangles constrained_triangles_inside(const Points2& points, const Segments& segments) {
  std::vector<std::pair<K::Point_2, int>> input;
  input.reserve(points.rows());
  for (Eigen::Index i = 0; i < points.rows(); ++i) input.emplace_back(K::Point_2(points(i, 0), points(i, 1)), static_cast<int>(i));
  Cdt cdt;
  cdt.insert(input.begin(), input.end());  // spatially sorted bulk insertion
  // Handles by input index (a merged duplicate maps to the surviving vertex).
  std::vector<Cdt::Vertex_handle> handle(points.rows());
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) handle[v->info()] = v;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (handle[i] != Cdt::Vertex_handle()) continue;
    Cdt::Locate_type type;
    int li;
    Cdt::Face_handle f = cdt.locate(input[i].first, type, li);
    if (type == Cdt::VERTEX) handle[i] = f->vertex(li);
  }
  for (Eigen::Index s = 0; s < segments.rows(); ++s) {
    Cdt::Vertex_handle a = handle[segments(s, 0)], b = handle[segments(s, 1)];
    if (a != Cdt::Vertex_handle() && b != Cdt::Vertex_handle() && a != b) cdt.insert_constraint(a, b);
  }
  mark_nesting(cdt);
  std::vector<int> flat;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info() % 2 != 1) continue;
    for (int k = 0; k < 3; ++k) flat.push_back(f->vertex(k)->info());
  }
  Triangles out(static_cast<Eigen::Index>(flat.size() / 3), 3);
  for (std::size_t k = 0; k < flat.size(); ++k) out(k / 3, k % 3) = flat[k];
  return out;
}

}  // namespace livecanvas
