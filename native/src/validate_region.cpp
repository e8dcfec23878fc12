#include "livecanvas/validate_region.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace livecanvas {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

std::string at(const Loop& loop, Eigen::Index i) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << loop(i, 0) << ", " << loop(i, 1) << ")";
  return s.str();
}

[[noreturn]] void fail(const std::string& message) { throw std::invalid_argument(message); }

struct Segment {
  int loop;
  Eigen::Index index;  // segment from point index to index + 1 (mod n)
  double xmin, xmax, ymin, ymax;
};

K::Point_2 point(const Loop& loop, Eigen::Index i) {
  return K::Point_2(loop(i % loop.rows(), 0), loop(i % loop.rows(), 1));
}

void check_crossings(const Region& region) {
  std::vector<Segment> segments;
  for (int l = 0; l < static_cast<int>(region.size()); ++l) {
    const Loop& loop = region[l];
    for (Eigen::Index i = 0; i < loop.rows(); ++i) {
      const Eigen::Index j = (i + 1) % loop.rows();
      segments.push_back({l, i, std::min(loop(i, 0), loop(j, 0)), std::max(loop(i, 0), loop(j, 0)),
                          std::min(loop(i, 1), loop(j, 1)), std::max(loop(i, 1), loop(j, 1))});
    }
  }
  // Sweep along x: only segments whose x-ranges overlap can meet.
  std::sort(segments.begin(), segments.end(),
            [](const Segment& a, const Segment& b) { return a.xmin < b.xmin; });
  for (std::size_t a = 0; a < segments.size(); ++a) {
    const Segment& s = segments[a];
    const Loop& ls = region[s.loop];
    const K::Segment_2 ks(point(ls, s.index), point(ls, s.index + 1));
    for (std::size_t b = a + 1; b < segments.size() && segments[b].xmin <= s.xmax; ++b) {
      const Segment& t = segments[b];
      if (t.ymin > s.ymax || t.ymax < s.ymin) continue;
      const Loop& lt = region[t.loop];
      const Eigen::Index n = ls.rows();
      if (s.loop == t.loop) {
        const bool t_follows = (s.index + 1) % n == t.index;
        const bool s_follows = (t.index + 1) % n == s.index;
        if (t_follows || s_follows) {
          // Neighbours share a point; they are wrong only when the loop doubles back on itself.
          const Eigen::Index first = t_follows ? s.index : t.index;
          const K::Point_2 p = point(ls, first), q = point(ls, first + 1), r = point(ls, first + 2);
          if (CGAL::orientation(p, q, r) == CGAL::COLLINEAR && (p - q) * (r - q) > 0) {
            fail("loop " + std::to_string(s.loop) + " doubles back on itself at point " +
                 std::to_string((first + 1) % n) + " " + at(ls, (first + 1) % n));
          }
          continue;
        }
      }
      const K::Segment_2 kt(point(lt, t.index), point(lt, t.index + 1));
      if (CGAL::do_intersect(ks, kt)) {
        if (s.loop == t.loop) {
          fail("loop " + std::to_string(s.loop) + " crosses itself: edge " +
               std::to_string(s.index) + " from " + at(ls, s.index) + " meets edge " +
               std::to_string(t.index) + " from " + at(lt, t.index) +
               " (self-intersecting boundary)");
        }
        fail("loops " + std::to_string(std::min(s.loop, t.loop)) + " and " +
             std::to_string(std::max(s.loop, t.loop)) + " cross or touch near " +
             at(ls, s.index) + "; loops must be disjoint (use region_boolean to merge them)");
      }
    }
  }
}

}  // namespace

void validate_region(const Region& region) {
  if (region.empty()) fail("the region has no boundary loops");
  for (int l = 0; l < static_cast<int>(region.size()); ++l) {
    const Loop& loop = region[l];
    const std::string name = "loop " + std::to_string(l);
    for (Eigen::Index i = 0; i < loop.rows(); ++i) {
      if (!std::isfinite(loop(i, 0)) || !std::isfinite(loop(i, 1))) {
        fail(name + ": point " + std::to_string(i) + " has a non-finite coordinate (NaN or inf)");
      }
      if (std::abs(loop(i, 0)) > kMaxRegionCoordinate || std::abs(loop(i, 1)) > kMaxRegionCoordinate) {
        fail(name + ": point " + std::to_string(i) + " lies farther than 1e12 from the origin " + at(loop, i) +
             " (coordinates must be within ±1e12)");
      }
    }
    const Eigen::Index n = loop.rows();
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index j = (i + 1) % n;
      if (n > 1 && loop(i, 0) == loop(j, 0) && loop(i, 1) == loop(j, 1)) {
        fail(name + ": points " + std::to_string(i) + " and " + std::to_string(j) +
             " are the same point " + at(loop, i) +
             " (duplicate consecutive points; enable repair to drop them)");
      }
    }
    if (n < 3) {
      fail(name + " has " + std::to_string(n) + " distinct points; a loop needs at least 3");
    }
  }
  // Crossings first: a symmetric bow-tie also has zero signed area, and "crosses itself" is
  // the message that helps.
  check_crossings(region);
  for (int l = 0; l < static_cast<int>(region.size()); ++l) {
    const Loop& loop = region[l];
    const double dx = loop.col(0).maxCoeff() - loop.col(0).minCoeff();
    const double dy = loop.col(1).maxCoeff() - loop.col(1).minCoeff();
    const double extent = std::max(dx, dy);
    if (!(std::abs(signed_area(loop)) > 1e-12 * extent * extent)) {
      fail("loop " + std::to_string(l) + " encloses zero area (its points are collinear or coincide)");
    }
  }
}

Region repair_region(const Region& region) {
  Region repaired;
  for (const Loop& loop : region) {
    std::vector<Eigen::Index> keep;
    for (Eigen::Index i = 0; i < loop.rows(); ++i) {
      const bool finite = std::isfinite(loop(i, 0)) && std::isfinite(loop(i, 1));
      if (!finite) {
        keep.push_back(i);  // not repairable: leave it for validate_region to report
        continue;
      }
      if (!keep.empty() && loop(keep.back(), 0) == loop(i, 0) && loop(keep.back(), 1) == loop(i, 1)) continue;
      keep.push_back(i);
    }
    while (keep.size() > 1 && loop(keep.front(), 0) == loop(keep.back(), 0) &&
           loop(keep.front(), 1) == loop(keep.back(), 1)) {
      keep.pop_back();
    }
    Loop cleaned(static_cast<Eigen::Index>(keep.size()), 2);
    for (std::size_t k = 0; k < keep.size(); ++k) cleaned.row(k) = loop.row(keep[k]);
    if (cleaned.rows() < 3 || signed_area(cleaned) == 0.0) continue;
    repaired.push_back(std::move(cleaned));
  }
  return repaired;
}

}  // namespace livecanvas
