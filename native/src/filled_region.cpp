#include "livecanvas/filled_region.h"

#include "livecanvas/trace_alpha_contours.h"
#include "livecanvas/validate_region.h"

#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <cmath>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace livecanvas {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using SegmentTraits = CGAL::Arr_segment_traits_2<K>;

// Each edge of the arrangement carries how many input edges run along it left to right, minus
// how many run right to left: where input edges overlap, their counts add up.
struct AddWindings {
  int operator()(int a, int b) const { return a + b; }
};
using Traits = CGAL::Arr_curve_data_traits_2<SegmentTraits, int, AddWindings>;
using Arrangement = CGAL::Arrangement_2<Traits>;
using Halfedge = Arrangement::Halfedge_const_handle;
using Face = Arrangement::Face_const_handle;

void check_finite(const Region& loops) {
  for (std::size_t l = 0; l < loops.size(); ++l)
    for (Eigen::Index i = 0; i < loops[l].rows(); ++i)
      if (!std::isfinite(loops[l](i, 0)) || !std::isfinite(loops[l](i, 1)))
        throw std::invalid_argument("loop " + std::to_string(l) + " point " + std::to_string(i) +
                                    " has a coordinate that is not finite");
      else if (std::abs(loops[l](i, 0)) > kMaxRegionCoordinate || std::abs(loops[l](i, 1)) > kMaxRegionCoordinate)
        throw std::invalid_argument("loop " + std::to_string(l) + " point " + std::to_string(i) +
                                    " lies farther than 1e12 from the origin (coordinates must be within ±1e12)");
}

std::vector<Traits::Curve_2> directed_edges(const Region& loops) {
  std::vector<Traits::Curve_2> curves;
  for (const Loop& loop : loops) {
    const Eigen::Index n = loop.rows();
    for (Eigen::Index i = 0; i < n; ++i) {
      const K::Point_2 p(loop(i, 0), loop(i, 1)), q(loop((i + 1) % n, 0), loop((i + 1) % n, 1));
      if (p == q) continue;
      curves.emplace_back(K::Segment_2(p, q), CGAL::compare_xy(p, q) == CGAL::SMALLER ? 1 : -1);
    }
  }
  return curves;
}

// The winding number of every face, from 0 on the unbounded face: crossing an edge from its
// right to its left adds the edge's count (the face of a halfedge lies on its left).
std::unordered_map<const void*, int> face_windings(const Arrangement& arr) {
  std::unordered_map<const void*, int> winding;
  std::deque<Face> queue;
  const Face unbounded = arr.unbounded_face();
  winding[&*unbounded] = 0;
  queue.push_back(unbounded);
  auto visit_ccb = [&](Arrangement::Ccb_halfedge_const_circulator ccb, int w) {
    auto h = ccb;
    do {
      const int along = h->direction() == CGAL::ARR_LEFT_TO_RIGHT ? h->curve().data() : -h->curve().data();
      const Face other = h->twin()->face();
      if (winding.emplace(&*other, w - along).second) queue.push_back(other);
    } while (++h != ccb);
  };
  while (!queue.empty()) {
    const Face f = queue.front();
    queue.pop_front();
    const int w = winding.at(&*f);
    for (auto ccb = f->outer_ccbs_begin(); ccb != f->outer_ccbs_end(); ++ccb) visit_ccb(*ccb, w);
    for (auto ccb = f->inner_ccbs_begin(); ccb != f->inner_ccbs_end(); ++ccb) visit_ccb(*ccb, w);
  }
  return winding;
}

using Point = std::pair<double, double>;

// Moves each copy of a point that several loops (or one loop twice) pass through into the
// filled wedge of that copy: counter-clockwise from the direction to the next point up to the
// direction to the previous one, since the filled side of every loop is on its left.
// The step is bounded by the loops' extent (the larger side of their bounding box).
void separate_pinches(std::vector<std::vector<Point>>& loops) {
  std::map<Point, int> uses;
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& loop : loops)
    for (const Point& p : loop) {
      ++uses[p];
      xmin = std::min(xmin, p.first), xmax = std::max(xmax, p.first);
      ymin = std::min(ymin, p.second), ymax = std::max(ymax, p.second);
    }
  const double extent = std::max(xmax - xmin, ymax - ymin);
  const double pi = std::acos(-1.0);
  for (auto& loop : loops) {
    const std::vector<Point> original = loop;
    const std::size_t n = original.size();
    for (std::size_t i = 0; i < n; ++i) {
      if (uses[original[i]] < 2) continue;
      const Point v = original[i], prev = original[(i + n - 1) % n], next = original[(i + 1) % n];
      const double to_next = std::atan2(next.second - v.second, next.first - v.first);
      const double to_prev = std::atan2(prev.second - v.second, prev.first - v.first);
      double sweep = to_prev - to_next;
      while (sweep <= 0.0) sweep += 2.0 * pi;
      while (sweep > 2.0 * pi) sweep -= 2.0 * pi;
      const double middle = to_next + 0.5 * sweep;
      const double shorter = std::min(std::hypot(next.first - v.first, next.second - v.second),
                                      std::hypot(prev.first - v.first, prev.second - v.second));
      const double step = std::min(1e-3 * shorter, 1e-6 * extent);
      loop[i] = {v.first + step * std::cos(middle), v.second + step * std::sin(middle)};
    }
  }
}

Region to_region(const std::vector<std::vector<Point>>& loops) {
  Region region;
  for (const auto& loop : loops) {
    Loop l(static_cast<Eigen::Index>(loop.size()), 2);
    for (std::size_t i = 0; i < loop.size(); ++i) l.row(static_cast<Eigen::Index>(i)) << loop[i].first, loop[i].second;
    region.push_back(std::move(l));
  }
  return region;
}

// Each loop simplified within tolerance, pieces smaller than tolerance² dropped, then pinches
// separated (simplifying can move where loops meet).
Region simplified(const std::vector<std::vector<Point>>& loops, double tolerance) {
  std::vector<std::vector<Point>> kept;
  for (const Loop& loop : to_region(loops)) {
    const Loop simple = simplify_loop(loop, tolerance);
    if (simple.rows() < 3 || std::abs(signed_area(simple)) < tolerance * tolerance) continue;
    std::vector<Point> points;
    for (Eigen::Index i = 0; i < simple.rows(); ++i) points.emplace_back(simple(i, 0), simple(i, 1));
    kept.push_back(std::move(points));
  }
  separate_pinches(kept);
  return to_region(kept);
}

}  // namespace

Region filled_region(const Region& loops, FillRule rule, double tolerance) {
  check_finite(loops);
  if (!(tolerance >= 0.0 && std::isfinite(tolerance)))
    throw std::invalid_argument("tolerance must be finite and >= 0, got " + std::to_string(tolerance));
  const std::vector<Traits::Curve_2> curves = directed_edges(loops);
  if (curves.empty()) return {};
  Arrangement arr;
  CGAL::insert(arr, curves.begin(), curves.end());

  const std::unordered_map<const void*, int> winding = face_windings(arr);
  auto filled = [&](Face f) {
    const int w = winding.at(&*f);
    return rule == FillRule::NonZero ? w != 0 : (w % 2) != 0;
  };
  auto boundary = [&](Halfedge h) { return filled(h->face()) && !filled(h->twin()->face()); };

  // Walk each boundary with the filled side on the left. At a vertex, turn through the filled
  // faces only (across edges with filled faces on both sides) to the next boundary edge, so that
  // where the filled area pinches to a point each side keeps its own loop.
  std::vector<std::vector<Point>> out;
  std::unordered_set<const void*> walked;
  for (auto e = arr.halfedges_begin(); e != arr.halfedges_end(); ++e) {
    const Halfedge start = e;
    if (!boundary(start) || walked.count(&*start)) continue;
    std::vector<Point> loop;
    Halfedge h = start;
    do {
      walked.insert(&*h);
      loop.emplace_back(CGAL::to_double(h->source()->point().x()), CGAL::to_double(h->source()->point().y()));
      Halfedge next = h->next();
      while (!boundary(next)) next = next->twin()->next();
      h = next;
    } while (h != start);
    if (loop.size() >= 3) out.push_back(std::move(loop));
  }
  if (tolerance > 0.0) {
    Region simple = simplified(out, tolerance);
    try {
      validate_region(simple);
      return simple;
    } catch (const std::invalid_argument&) {
      // Simplifying made two loops meet: the exact result below is valid.
    }
  }
  separate_pinches(out);
  return to_region(out);
}

}  // namespace livecanvas
