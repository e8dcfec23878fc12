#include "livecanvas/region_boolean.h"

#include "livecanvas/oriented_region.h"
#include "livecanvas/validate_region.h"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_set_2.h>

#include <stdexcept>

namespace livecanvas {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<K>;
using PolygonSet = CGAL::Polygon_set_2<K>;

Polygon to_polygon(const Loop& loop) {
  Polygon p;
  for (Eigen::Index i = 0; i < loop.rows(); ++i) p.push_back(K::Point_2(loop(i, 0), loop(i, 1)));
  return p;
}

PolygonSet to_set(const Region& region, const char* name) {
  try {
    validate_region(region);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(name) + ": " + e.what());
  }
  const Region oriented = oriented_region(region);
  // Symmetric difference of all loops is exactly even-odd filling, and needs no pairing of
  // holes with their outer boundaries.
  PolygonSet set;
  for (const Loop& loop : oriented) {
    Polygon p = to_polygon(loop);
    if (p.orientation() == CGAL::CLOCKWISE) p.reverse_orientation();
    set.symmetric_difference(p);
  }
  return set;
}

Loop to_loop(const Polygon& p) {
  Loop loop(static_cast<Eigen::Index>(p.size()), 2);
  Eigen::Index i = 0;
  for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v, ++i) loop.row(i) << CGAL::to_double(v->x()), CGAL::to_double(v->y());
  return loop;
}

}  // namespace

Region region_boolean(const Region& a, const Region& b, BooleanOperation op) {
  PolygonSet result = to_set(a, "first region");
  const PolygonSet other = to_set(b, "second region");
  switch (op) {
    case BooleanOperation::Union: result.join(other); break;
    case BooleanOperation::Intersection: result.intersection(other); break;
    case BooleanOperation::Difference: result.difference(other); break;
  }
  std::vector<PolygonWithHoles> pieces;
  result.polygons_with_holes(std::back_inserter(pieces));
  Region out;
  for (const PolygonWithHoles& piece : pieces) {
    if (piece.is_unbounded()) throw std::logic_error("region_boolean: unbounded result");
    Polygon outer = piece.outer_boundary();
    if (outer.orientation() == CGAL::CLOCKWISE) outer.reverse_orientation();
    out.push_back(to_loop(outer));
    for (auto h = piece.holes_begin(); h != piece.holes_end(); ++h) {
      Polygon hole = *h;
      if (hole.orientation() == CGAL::COUNTERCLOCKWISE) hole.reverse_orientation();
      out.push_back(to_loop(hole));
    }
  }
  return out;
}

}  // namespace livecanvas
