#include "livecanvas/lloyd_relax_in_region.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace livecanvas {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;

Dt triangulate(const std::vector<std::pair<K::Point_2, int>>& points) {
  Dt dt;
  dt.insert(points.begin(), points.end());
  return dt;
}

// Segment (a, b) is encroached when some other site lies strictly inside its diametral disk;
// the site nearest the midpoint decides.
bool encroached(const Dt& dt, const K::Point_2& a, const K::Point_2& b, Dt::Vertex_handle hint) {
  const K::Point_2 m = CGAL::midpoint(a, b);
  const double r2 = CGAL::squared_distance(a, b) / 4.0;
  Dt::Vertex_handle v = dt.nearest_vertex(m, hint->face());
  if (v->point() == a || v->point() == b) return false;
  return CGAL::squared_distance(v->point(), m) < r2;
}

void build_disk_grid(LloydData& d) {
  const Eigen::Index s = d.segments.rows();
  d.disk_centres.resize(s, 2);
  d.disk_radius2.resize(s);
  double max_diameter = 0.0;
  for (Eigen::Index i = 0; i < s; ++i) {
    const Eigen::RowVector2d a = d.boundary.row(d.segments(i, 0)), b = d.boundary.row(d.segments(i, 1));
    d.disk_centres.row(i) = 0.5 * (a + b);
    d.disk_radius2(i) = (b - a).squaredNorm() / 4.0;
    max_diameter = std::max(max_diameter, (b - a).norm());
  }
  const Eigen::RowVector2d lo = d.boundary.colwise().minCoeff(), hi = d.boundary.colwise().maxCoeff();
  const double extent = std::max(hi(0) - lo(0), hi(1) - lo(1));
  // Cells no smaller than a disk (so a disk touches at most 4) and no more than ~4 per disk.
  d.cell = std::max({max_diameter, extent / std::sqrt(4.0 * static_cast<double>(s) + 1.0), 1e-300});
  d.origin = lo.transpose();
  d.nx = static_cast<int>((hi(0) - lo(0)) / d.cell) + 1;
  d.ny = static_cast<int>((hi(1) - lo(1)) / d.cell) + 1;
  std::vector<std::vector<int>> cells(static_cast<std::size_t>(d.nx) * d.ny);
  for (Eigen::Index i = 0; i < s; ++i) {
    const double r = std::sqrt(d.disk_radius2(i));
    const int x0 = std::max(0, static_cast<int>((d.disk_centres(i, 0) - r - lo(0)) / d.cell));
    const int x1 = std::min(d.nx - 1, static_cast<int>((d.disk_centres(i, 0) + r - lo(0)) / d.cell));
    const int y0 = std::max(0, static_cast<int>((d.disk_centres(i, 1) - r - lo(1)) / d.cell));
    const int y1 = std::min(d.ny - 1, static_cast<int>((d.disk_centres(i, 1) + r - lo(1)) / d.cell));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) cells[static_cast<std::size_t>(y) * d.nx + x].push_back(static_cast<int>(i));
  }
  d.cell_start.assign(cells.size() + 1, 0);
  d.cell_disks.clear();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    d.cell_disks.insert(d.cell_disks.end(), cells[c].begin(), cells[c].end());
    d.cell_start[c + 1] = static_cast<int>(d.cell_disks.size());
  }
}

}  // namespace

void lloyd_precompute(const Region& region, int max_splits, LloydData& data) {
  std::vector<std::vector<Eigen::RowVector2d>> loops;
  for (const Loop& loop : region) {
    std::vector<Eigen::RowVector2d> pts;
    for (Eigen::Index i = 0; i < loop.rows(); ++i) pts.push_back(loop.row(i));
    loops.push_back(std::move(pts));
  }
  int splits = 0;
  int unprotected = 0;
  for (;;) {
    std::vector<std::pair<K::Point_2, int>> points;
    for (const auto& loop : loops)
      for (const auto& p : loop) points.emplace_back(K::Point_2(p(0), p(1)), static_cast<int>(points.size()));
    const Dt dt = triangulate(points);
    std::vector<Dt::Vertex_handle> handle(points.size());
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) handle[v->info()] = v;
    bool any = false;
    unprotected = 0;
    std::size_t base = 0;
    for (auto& loop : loops) {
      std::vector<Eigen::RowVector2d> refined;
      for (std::size_t i = 0; i < loop.size(); ++i) {
        const std::size_t j = (i + 1) % loop.size();
        refined.push_back(loop[i]);
        Dt::Vertex_handle hint = handle[base + i] != Dt::Vertex_handle() ? handle[base + i] : dt.finite_vertices_begin();
        if (!encroached(dt, points[base + i].first, points[base + j].first, hint)) continue;
        if (splits < max_splits) {
          refined.push_back(0.5 * (loop[i] + loop[j]));
          ++splits;
          any = true;
        } else {
          ++unprotected;
        }
      }
      base += loop.size();
      loop.swap(refined);
    }
    if (!any) break;
  }
  Eigen::Index total = 0;
  for (const auto& loop : loops) total += static_cast<Eigen::Index>(loop.size());
  data.boundary.resize(total, 2);
  data.segments.resize(total, 2);
  Eigen::Index row = 0;
  for (const auto& loop : loops) {
    const Eigen::Index n = static_cast<Eigen::Index>(loop.size());
    for (Eigen::Index i = 0; i < n; ++i) {
      data.boundary.row(row + i) = loop[i];
      data.segments.row(row + i) << static_cast<int>(row + i), static_cast<int>(row + (i + 1) % n);
    }
    row += n;
  }
  build_disk_grid(data);
  data.unprotected_segments = unprotected;
}

namespace {

// Index of a diametral disk holding (x, y) strictly inside, or -1.
int containing_disk(const LloydData& d, double x, double y) {
  const double fx = (x - d.origin(0)) / d.cell, fy = (y - d.origin(1)) / d.cell;
  if (!(fx >= 0.0 && fy >= 0.0)) return -1;
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  if (cx >= d.nx || cy >= d.ny) return -1;
  const std::size_t c = static_cast<std::size_t>(cy) * d.nx + cx;
  for (int k = d.cell_start[c]; k < d.cell_start[c + 1]; ++k) {
    const int i = d.cell_disks[k];
    const double dx = x - d.disk_centres(i, 0), dy = y - d.disk_centres(i, 1);
    if (dx * dx + dy * dy < d.disk_radius2(i)) return i;
  }
  return -1;
}

}  // namespace

bool lloyd_point_forbidden(const LloydData& d, double x, double y) { return containing_disk(d, x, y) >= 0; }

LloydReport lloyd_solve(const LloydData& data, int iterations, Loop& sites) {
  if (iterations < 0) throw std::invalid_argument("lloyd_solve: iterations must be >= 0");
  LloydReport report;
  report.unprotected_segments = data.unprotected_segments;
  const int nb = static_cast<int>(data.boundary.rows());
  const int ns = static_cast<int>(sites.rows());
  if (ns == 0) return report;
  std::vector<std::pair<K::Point_2, int>> points(nb + ns);
  for (int i = 0; i < nb; ++i) points[i] = {K::Point_2(data.boundary(i, 0), data.boundary(i, 1)), i};
  std::vector<K::Point_2> centres;
  std::vector<char> frozen(ns, 0);
  for (int it = 0; it < iterations; ++it) {
    for (int i = 0; i < ns; ++i) points[nb + i] = {K::Point_2(sites(i, 0), sites(i, 1)), nb + i};
    Dt dt = triangulate(points);
    centres.clear();
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
      f->info() = static_cast<int>(centres.size());
      centres.push_back(CGAL::circumcenter(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()));
    }
    if (data.unprotected_segments > 0 && it == 0) {
      // Cells next to a segment that could not be protected may cross the boundary: pin them.
      for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
        if (v->info() >= nb) continue;
        const int s = v->info();
        const K::Point_2 a = points[data.segments(s, 0)].first, b = points[data.segments(s, 1)].first;
        if (!encroached(dt, a, b, v)) continue;
        auto n = dt.incident_vertices(v), done = n;
        do {
          if (!dt.is_infinite(n) && n->info() >= nb) frozen[n->info() - nb] = 1;
        } while (++n != done);
      }
    }
    double energy = 0.0, moved2 = 0.0;
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
      const int id = v->info() - nb;
      if (id < 0 || frozen[id]) continue;
      const double sx = v->point().x(), sy = v->point().y();
      double area2 = 0.0, mx = 0.0, my = 0.0, e = 0.0;
      bool bounded = true;
      auto f = dt.incident_faces(v), done = f;
      std::vector<const K::Point_2*> ring;
      do {
        if (dt.is_infinite(f)) {
          bounded = false;
          break;
        }
        ring.push_back(&centres[f->info()]);
      } while (++f != done);
      if (!bounded || ring.size() < 3) continue;
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const K::Point_2& p = *ring[k];
        const K::Point_2& q = *ring[(k + 1) % ring.size()];
        const double ax = p.x() - sx, ay = p.y() - sy, bx = q.x() - sx, by = q.y() - sy;
        const double cross = ax * by - ay * bx;  // twice the fan triangle's area
        area2 += cross;
        mx += (ax + bx) * cross;
        my += (ay + by) * cross;
        e += cross / 12.0 * (ax * ax + ay * ay + bx * bx + by * by + ax * bx + ay * by);
      }
      if (!(area2 > 0.0)) continue;
      energy += e;
      double cx = sx + mx / (3.0 * area2), cy = sy + my / (3.0 * area2);
      if (const int disk = containing_disk(data, cx, cy); disk >= 0) {
        // The centroid is off limits: take the nearest allowed point instead, just outside the
        // disk along the ray from its centre, if that point is still inside the site's own
        // (convex) cell and so inside the region. Refusing the move outright can leave a site
        // stuck in the wedge beside a boundary vertex, making a thin triangle.
        ++report.refused_moves;
        const double mx0 = data.disk_centres(disk, 0), my0 = data.disk_centres(disk, 1);
        const double dx = cx - mx0, dy = cy - my0, dist = std::sqrt(dx * dx + dy * dy);
        if (!(dist > 0.0)) continue;
        const double reach = std::sqrt(data.disk_radius2(disk)) * (1.0 + 1e-9) / dist;
        const double px = mx0 + dx * reach, py = my0 + dy * reach;
        bool inside = !lloyd_point_forbidden(data, px, py);
        for (std::size_t k = 0; k < ring.size() && inside; ++k) {
          const K::Point_2& p = *ring[k];
          const K::Point_2& q = *ring[(k + 1) % ring.size()];
          inside = (q.x() - p.x()) * (py - p.y()) - (q.y() - p.y()) * (px - p.x()) >= 0.0;
        }
        if (!inside) continue;
        cx = px;
        cy = py;
      }
      moved2 = std::max(moved2, (cx - sx) * (cx - sx) + (cy - sy) * (cy - sy));
      sites(id, 0) = cx;
      sites(id, 1) = cy;
    }
    report.energy.push_back(energy);
    report.iterations = it + 1;
    if (moved2 == 0.0) break;
  }
  return report;
}

}  // namespace livecanvas
