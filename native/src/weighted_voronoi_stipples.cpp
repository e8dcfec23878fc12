#include "livecanvas/weighted_voronoi_stipples.h"

#include "livecanvas/cancel.h"

#include "livecanvas/deterministic_random.h"
#include "livecanvas/draw_dots.h"
#include "parallel_tiles.h"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace livecanvas {
namespace {

// Exact predicates keep the triangulation valid whatever the configuration; constructions
// (circumcentres) may round, which only moves span ends by ~1e-13 px.
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;  // stipple index, -1 for guards
using Fb = CGAL::Triangulation_face_base_with_info_2<int, K>;    // index of its circumcentre
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Dt = CGAL::Delaunay_triangulation_2<K, Tds>;

constexpr long long kMaxPixels = 1LL << 28;
constexpr long long kMaxStipples = 10'000'000;
constexpr int kMaxIterations = 1'000'000;
// Start positions beyond this are surely a unit mistake; far-off sites would also cost the
// circumcentres their precision.
constexpr double kMaxCoordinate = 1e8;
// Sites closer than this are separated before triangulating: the Voronoi vertices of a
// near-coincident pair are constructed from nearly cancelling differences.
constexpr double kMinSeparation = 1e-6;
// The first separating nudge; it doubles on every retry, so that even millions of coincident
// stipples are spread out in a few rounds.
constexpr double kFirstNudge = 1e-3;
constexpr int kMaxNudgeRounds = 40;
// constexpr: CGAL's -frounding-math keeps the compiler from folding a plain 1.0 / 3.0.
constexpr double kThird = 1.0 / 3.0;

struct Image {
  const float* density;
  int width, height;
  double total;  // density integral, summed in row-major order
};

Image checked_image(const float* density, int width, int height) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("weighted Voronoi stipples: the density image must be at least 1 by 1 pixel, got " +
                                std::to_string(width) + " by " + std::to_string(height));
  }
  if (static_cast<long long>(width) * height > kMaxPixels) {
    throw std::invalid_argument("weighted Voronoi stipples: the density image has more than 2^28 pixels");
  }
  if (density == nullptr) throw std::invalid_argument("weighted Voronoi stipples: the density pointer is null");
  double total = 0.0;
  for (int j = 0; j < height; ++j) {
    const float* row = density + static_cast<std::size_t>(j) * width;
    for (int i = 0; i < width; ++i) {
      const float v = row[i];
      // !(v >= 0) also catches NaN.
      if (!(v >= 0.0f) || !std::isfinite(v)) {
        std::ostringstream msg;
        msg << "weighted Voronoi stipples: density must be finite and >= 0, pixel (" << i << ", " << j << ") is " << v;
        throw std::invalid_argument(msg.str());
      }
      total += v;
    }
  }
  if (!(total > 0.0)) throw std::invalid_argument("weighted Voronoi stipples: density is zero everywhere");
  return {density, width, height, total};
}

void check_settings(const StippleSettings& s) {
  if (s.iterations < 0 || s.iterations > kMaxIterations) {
    throw std::invalid_argument("weighted Voronoi stipples: iterations must be in [0, 1000000], got " +
                                std::to_string(s.iterations));
  }
  if (!(s.stop_when_moved_below >= 0.0) || !std::isfinite(s.stop_when_moved_below)) {
    throw std::invalid_argument("weighted Voronoi stipples: stop_when_moved_below must be finite and >= 0");
  }
  if (s.threads < 0) {
    throw std::invalid_argument("weighted Voronoi stipples: thread count must be >= 0 (0 = hardware concurrency), got " +
                                std::to_string(s.threads));
  }
}

void check_points(const Points2& p) {
  if (p.rows() < 1) throw std::invalid_argument("weighted Voronoi stipples: no start points");
  if (p.rows() > kMaxStipples) {
    throw std::invalid_argument("weighted Voronoi stipples: more than 10000000 stipples");
  }
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    for (int c = 0; c < 2; ++c) {
      if (!std::isfinite(p(i, c)) || std::abs(p(i, c)) > kMaxCoordinate) {
        throw std::invalid_argument("weighted Voronoi stipples: start point " + std::to_string(i) +
                                    " is not finite or further than 1e8 px from the origin");
      }
    }
  }
}

// Draws count stipples with probability proportional to the density, each uniform in its
// pixel: the distribution rejection sampling gives, but in bounded time (rejection needs
// max/mean tries per stipple, unbounded for a single dark pixel in a white image) and with no
// per-pixel memory. Sorted uniform targets in [0, total) are matched to the pixels in one sweep
// of the cumulative density.
Points2 sample_density(const Image& im, int count, DeterministicRandom& rng) {
  std::vector<double> targets(static_cast<std::size_t>(count));
  for (double& t : targets) t = rng.uniform() * im.total;
  std::sort(targets.begin(), targets.end());
  Points2 p(count, 2);
  std::size_t next = 0;
  double cumulative = 0.0;
  int last_i = 0, last_j = 0;  // the last dark pixel, for targets that rounding left over
  for (int j = 0; j < im.height && next < targets.size(); ++j) {
    const float* row = im.density + static_cast<std::size_t>(j) * im.width;
    for (int i = 0; i < im.width && next < targets.size(); ++i) {
      if (row[i] <= 0.0f) continue;
      cumulative += row[i];
      last_i = i;
      last_j = j;
      for (; next < targets.size() && targets[next] < cumulative; ++next) {
        p(static_cast<Eigen::Index>(next), 0) = i + rng.uniform();
        p(static_cast<Eigen::Index>(next), 1) = j + rng.uniform();
      }
    }
  }
  for (; next < targets.size(); ++next) {
    p(static_cast<Eigen::Index>(next), 0) = last_i + rng.uniform();
    p(static_cast<Eigen::Index>(next), 1) = last_j + rng.uniform();
  }
  return p;
}

// A Hilbert curve order of the points (16 bits per axis over their bounding box, ties by
// index). Inserting along it keeps point location short, and it puts the vertices, faces,
// per-stipple arrays and density rows of consecutive cells near each other in memory: cache
// misses, not arithmetic, dominate the cost of the cells otherwise.
std::vector<int> hilbert_order(const Points2& p) {
  const Eigen::Index n = p.rows();
  const double x0 = p.col(0).minCoeff(), y0 = p.col(1).minCoeff();
  const double extent = std::max({p.col(0).maxCoeff() - x0, p.col(1).maxCoeff() - y0, 1e-300});
  const double scale = 65535.0 / extent;
  std::vector<std::pair<std::uint32_t, int>> key(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    std::uint32_t x = static_cast<std::uint32_t>((p(i, 0) - x0) * scale);
    std::uint32_t y = static_cast<std::uint32_t>((p(i, 1) - y0) * scale);
    std::uint32_t d = 0;
    for (std::uint32_t q = 1u << 15; q > 0; q >>= 1) {
      const std::uint32_t rx = (x & q) ? 1 : 0, ry = (y & q) ? 1 : 0;
      d += q * q * ((3 * rx) ^ ry);
      // Turn the quadrant so that the sub-curve joins its neighbours (only bits below q are
      // read from here on, so flipping all of them is fine).
      if (ry == 0) {
        if (rx == 1) {
          x = ~x;
          y = ~y;
        }
        std::swap(x, y);
      }
    }
    key[static_cast<std::size_t>(i)] = {d, static_cast<int>(i)};
  }
  std::sort(key.begin(), key.end());
  std::vector<int> order(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = key[i].second;
  return order;
}

// Reused across iterations so that a relaxation allocates its buffers once.
class CellBuilder {
 public:
  // Computes the cells of pts (nudging near-coincident ones apart, in place) into out. Fastest
  // when pts is in Hilbert order.
  void build(const Image& im, Points2& pts, DeterministicRandom& rng, StippleCells& out, int threads) {
    triangulate(im, pts, rng, threads);
    circumcentres(threads);
    const Eigen::Index n = pts.rows();
    out.centroids.resize(n, 2);
    out.mass.resize(n);
    // The cells are independent once the triangulation is made: integrated in parallel
    // chunks (each cell writes its own rows), their energies summed afterwards in index
    // order, so the bits depend on no thread count.
    cell_energy_.resize(static_cast<std::size_t>(n));
    constexpr std::size_t kCellsPerChunk = 512;
    draw_detail::parallel_ranges(static_cast<std::size_t>(n), kCellsPerChunk, threads, [&](int, std::size_t i0, std::size_t i1) {
      Polygon polygon;
      for (std::size_t i = i0; i < i1; ++i)
        cell_energy_[i] = integrate_cell(im, pts, static_cast<Eigen::Index>(i), out, polygon);
    });
    double energy = 0.0;
    for (const double e : cell_energy_) energy += e;
    out.energy = energy;
    out.points = pts;
  }

 private:
  void triangulate(const Image& im, Points2& pts, DeterministicRandom& rng, int threads) {
    if (moved_in_place(pts, threads)) return;
    const Eigen::Index n = pts.rows();
    vertex_of_.resize(static_cast<std::size_t>(n));
    std::vector<char> nudge(static_cast<std::size_t>(n));
    double step = kFirstNudge;
    for (int round = 0;; ++round, step *= 2.0) {
      // Four guard sites far enough out that every point of the bounding box is nearer to
      // some stipple than to any guard (guards at c ± 4s, box half-size s): every stipple's
      // cell is bounded, and no image pixel is lost to a guard.
      double x0 = 0.0, y0 = 0.0, x1 = im.width, y1 = im.height;
      for (Eigen::Index i = 0; i < n; ++i) {
        x0 = std::min(x0, pts(i, 0));
        x1 = std::max(x1, pts(i, 0));
        y0 = std::min(y0, pts(i, 1));
        y1 = std::max(y1, pts(i, 1));
      }
      const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
      const double g = 4.0 * 0.5 * std::max(x1 - x0, y1 - y0);
      box_ = {x0, y0, x1, y1};
      built_ = false;
      dt_.clear();
      const double gx[4] = {cx - g, cx + g, cx + g, cx - g}, gy[4] = {cy - g, cy - g, cy + g, cy + g};
      for (int k = 0; k < 4; ++k) dt_.insert(K::Point_2(gx[k], gy[k]))->info() = -1;
      // In index order with the last vertex as the hint: a short walk when pts is sorted.
      bool any = false;
      std::fill(nudge.begin(), nudge.end(), 0);
      Dt::Face_handle hint = dt_.finite_vertices_begin()->face();
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::size_t before = dt_.number_of_vertices();
        const Dt::Vertex_handle v = dt_.insert(K::Point_2(pts(i, 0), pts(i, 1)), hint);
        hint = v->face();
        if (dt_.number_of_vertices() == before) {
          // Exactly on an earlier stipple: CGAL returned that one's vertex.
          nudge[static_cast<std::size_t>(i)] = any = true;
          continue;
        }
        v->info() = static_cast<int>(i);
        vertex_of_[static_cast<std::size_t>(i)] = v;
      }
      // The nearest neighbour of every site is a Delaunay neighbour, so the edges find every
      // near-coincident pair.
      for (auto e = dt_.finite_edges_begin(); e != dt_.finite_edges_end(); ++e) {
        const auto a = e->first->vertex(Dt::cw(e->second)), b = e->first->vertex(Dt::ccw(e->second));
        if (a->info() < 0 || b->info() < 0) continue;
        if (CGAL::squared_distance(a->point(), b->point()) < kMinSeparation * kMinSeparation) {
          nudge[static_cast<std::size_t>(std::max(a->info(), b->info()))] = any = true;
        }
      }
      if (!any) {
        built_ = true;
        return;
      }
      if (round == kMaxNudgeRounds) {
        throw std::runtime_error("weighted Voronoi stipples: could not separate coincident stipples");
      }
      // A random direction per nudged stipple, in index order: deterministic from the seed.
      for (std::size_t i = 0; i < nudge.size(); ++i) {
        if (!nudge[i]) continue;
        const double angle = 2.0 * M_PI * rng.uniform();
        const double r = step * (0.5 + 0.5 * rng.uniform());
        pts(static_cast<Eigen::Index>(i), 0) += r * std::cos(angle);
        pts(static_cast<Eigen::Index>(i), 1) += r * std::sin(angle);
      }
    }
  }

  // Lloyd moves stipples a little per iteration, and the triangulation of the last iteration
  // mostly stays Delaunay: move its vertices and restore the Delaunay property by edge flips
  // (Lawson), several times cheaper than building anew. Possible while every face keeps its
  // orientation (the mesh is then still a valid triangulation of the same guard square) and
  // the stipples stay in the box the guards were placed for; false (rebuild) otherwise. The
  // result is the Delaunay triangulation again, so the cells are the same; only cocircular
  // ties may split differently, deterministically.
  bool moved_in_place(const Points2& pts, int threads) {
    const Eigen::Index n = pts.rows();
    if (!built_ || static_cast<std::size_t>(n) != vertex_of_.size()) return false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!(pts(i, 0) >= box_[0] && pts(i, 0) <= box_[2] && pts(i, 1) >= box_[1] && pts(i, 1) <= box_[3])) {
        return false;
      }
    }
    built_ = false;  // until the flips are done
    for (Eigen::Index i = 0; i < n; ++i) vertex_of_[static_cast<std::size_t>(i)]->set_point(K::Point_2(pts(i, 0), pts(i, 1)));
    // The checks below only read the triangulation: they run in parallel over the faces (each
    // face numbered in its info() until circumcentres() overwrites it), and only the flips
    // themselves, in the order a serial pass would make them, run on one thread.
    list_faces();
    const auto orientation = dt_.geom_traits().orientation_2_object();
    if (!all_faces(threads, [&](Dt::Face_handle f) {
          return orientation(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point()) == CGAL::LEFT_TURN;
        }))
      return false;
    // Lawson's flips, edges taken as a serial pass takes them (last listed first, then the
    // four outer edges of each flip). Whether an edge of the first list needs a flip is
    // computed for all of them up front; the answer holds while neither of its two faces has
    // been flipped since, and is computed again when one has.
    flips_.clear();
    for (auto e = dt_.finite_edges_begin(); e != dt_.finite_edges_end(); ++e) flips_.push_back(*e);
    needs_flip_.assign(flips_.size(), 0);
    draw_detail::parallel_ranges(flips_.size(), kFacesPerChunk, threads, [&](int, std::size_t k0, std::size_t k1) {
      for (std::size_t k = k0; k < k1; ++k) needs_flip_[k] = should_flip(flips_[k].first, flips_[k].second);
    });
    flipped_.assign(faces_.size(), 0);
    std::size_t first_list_left = flips_.size();  // the first list lies below this on the stack
    while (!flips_.empty()) {
      const Dt::Face_handle f = flips_.back().first;
      const int i = flips_.back().second;
      flips_.pop_back();
      bool flip;
      if (flips_.size() < first_list_left) {
        first_list_left = flips_.size();
        const bool touched = flipped_[static_cast<std::size_t>(f->info())] ||
                             flipped_[static_cast<std::size_t>(f->neighbor(i)->info())];
        flip = touched ? should_flip(f, i) : needs_flip_[first_list_left] != 0;
      } else {
        flip = should_flip(f, i);
      }
      if (!flip) continue;
      const Dt::Face_handle fi = f->neighbor(i);
      const int mi = dt_.tds().mirror_index(f, i);
      dt_.tds().flip(f, i);
      flipped_[static_cast<std::size_t>(f->info())] = flipped_[static_cast<std::size_t>(fi->info())] = 1;
      // The four outer edges of the flipped quadrilateral, as CGAL's own restore does.
      flips_.emplace_back(f, i);
      flips_.emplace_back(f, Dt::cw(i));
      flips_.emplace_back(fi, Dt::cw(mi));
      flips_.emplace_back(fi, mi);
    }
    // No two stipples nearer than kMinSeparation (each edge seen from both its faces).
    const bool separated = all_faces(threads, [&](Dt::Face_handle f) {
      for (int k = 0; k < 3; ++k) {
        const auto a = f->vertex(Dt::cw(k)), b = f->vertex(Dt::ccw(k));
        if (a->info() >= 0 && b->info() >= 0 &&
            CGAL::squared_distance(a->point(), b->point()) < kMinSeparation * kMinSeparation)
          return false;
      }
      return true;
    });
    if (!separated) return false;  // the rebuild nudges them apart
    built_ = true;
    return true;
  }

  // Whether edge (f, i) is not locally Delaunay and so is to be flipped (never an edge of the
  // infinite face). Reads only.
  bool should_flip(Dt::Face_handle f, int i) const {
    if (dt_.is_infinite(f->vertex(i))) return false;
    const Dt::Face_handle fi = f->neighbor(i);
    const Dt::Vertex_handle vm = fi->vertex(dt_.tds().mirror_index(f, i));
    if (dt_.is_infinite(vm)) return false;
    // Symbolic perturbation breaks cocircular ties consistently, so the flips terminate.
    return dt_.side_of_oriented_circle(f, vm->point(), true) == CGAL::ON_POSITIVE_SIDE;
  }

  static constexpr std::size_t kFacesPerChunk = 4096;

  // faces_: every face, finite or not, numbered by its info() in iteration order.
  void list_faces() {
    faces_.clear();
    for (auto f = dt_.all_faces_begin(); f != dt_.all_faces_end(); ++f) {
      f->info() = static_cast<int>(faces_.size());
      faces_.push_back(f);
    }
  }

  // Whether test(f) holds for every finite face, the faces checked in parallel chunks.
  template <class Test>
  bool all_faces(int threads, const Test& test) {
    std::vector<char> ok(static_cast<std::size_t>(draw_detail::chunk_count(faces_.size(), kFacesPerChunk)), 1);
    draw_detail::parallel_ranges(faces_.size(), kFacesPerChunk, threads, [&](int c, std::size_t k0, std::size_t k1) {
      for (std::size_t k = k0; k < k1; ++k)
        if (!dt_.is_infinite(faces_[k]) && !test(faces_[k])) {
          ok[static_cast<std::size_t>(c)] = 0;
          return;
        }
    });
    return std::all_of(ok.begin(), ok.end(), [](char v) { return v != 0; });
  }

  // One circumcentre per face, stored once: the two cells sharing a Voronoi edge then read
  // the same two endpoints, cut every row at the same bits, and their spans tile the row.
  void circumcentres(int threads) {
    finite_faces_.clear();
    for (auto f = dt_.finite_faces_begin(); f != dt_.finite_faces_end(); ++f) {
      f->info() = static_cast<int>(finite_faces_.size());
      finite_faces_.push_back(f);
    }
    ccx_.resize(finite_faces_.size());
    ccy_.resize(finite_faces_.size());
    const auto circumcenter = dt_.geom_traits().construct_circumcenter_2_object();
    draw_detail::parallel_ranges(finite_faces_.size(), kFacesPerChunk, threads, [&](int, std::size_t k0, std::size_t k1) {
      for (std::size_t k = k0; k < k1; ++k) {
        const Dt::Face_handle f = finite_faces_[k];
        const K::Point_2 p = circumcenter(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
        ccx_[k] = p.x();
        ccy_[k] = p.y();
      }
    });
  }

  // The cell of stipple s: its mass and centroid into out, its energy returned.
  // A cell's polygon (circumcentres, counter-clockwise): one per thread.
  struct Polygon {
    std::vector<double> x, y;
  };

  double integrate_cell(const Image& im, const Points2& pts, Eigen::Index s, StippleCells& out, Polygon& polygon) const {
    std::vector<double>& polx_ = polygon.x;
    std::vector<double>& poly_ = polygon.y;
    const double px = pts(s, 0), py = pts(s, 1);
    out.centroids(s, 0) = px;
    out.centroids(s, 1) = py;
    out.mass(s) = 0.0;

    // The cell polygon: circumcentres of the incident faces, counter-clockwise.
    polx_.clear();
    poly_.clear();
    auto f = dt_.incident_faces(vertex_of_[static_cast<std::size_t>(s)]), done = f;
    std::size_t bottom = 0;
    double ymax = -std::numeric_limits<double>::infinity();
    bool finite = true;
    do {
      // Guards enclose every stipple, so this cannot happen; a cell left empty is safe.
      if (dt_.is_infinite(f)) return 0.0;
      const std::size_t c = static_cast<std::size_t>(f->info());
      if (!poly_.empty() && ccy_[c] < poly_[bottom]) bottom = poly_.size();
      ymax = std::max(ymax, ccy_[c]);
      finite = finite && std::isfinite(ccx_[c]) && std::isfinite(ccy_[c]);
      polx_.push_back(ccx_[c]);
      poly_.push_back(ccy_[c]);
    } while (++f != done);
    if (!finite) return 0.0;  // an overflowed construction (never seen): leave the cell empty
    const double ymin = poly_[bottom];

    // Rows whose centre line y = j + 0.5 has ymin <= y < ymax; half-open, so that a row through
    // a Voronoi vertex is cut once on each side of the cell.
    const int j0 = ceil_in(ymin - 0.5, im.height), j1 = ceil_in(ymax - 0.5, im.height);
    const std::size_t m = poly_.size();
    const double width = im.width;
    // Walk up both sides from the bottom vertex: the right side counter-clockwise, the left
    // side clockwise. Each side's current edge (lower end r or l) satisfies
    // y(lower) <= y < y(upper); the top vertex (y = ymax > y) stops both walks on their side.
    // The slope is taken from the lower end to the upper one, so the cell on the other side
    // of the edge computes the same bits and the two spans meet exactly.
    std::size_t r = bottom, l = bottom;
    double slope_r = 0.0, slope_l = 0.0;
    bool edge_r = false, edge_l = false;
    double mass = 0.0, mx = 0.0, my = 0.0, energy = 0.0;  // moments about the stipple
    for (int j = j0; j < j1; ++j) {
      const double yc = j + 0.5;
      for (std::size_t steps = 0; steps < m; ++steps) {
        const std::size_t next = r + 1 == m ? 0 : r + 1;
        if (edge_r && poly_[next] > yc) break;
        if (poly_[next] <= yc) {
          r = next;
          edge_r = false;
          continue;
        }
        slope_r = (polx_[next] - polx_[r]) / (poly_[next] - poly_[r]);
        edge_r = true;
        break;
      }
      for (std::size_t steps = 0; steps < m; ++steps) {
        const std::size_t next = l == 0 ? m - 1 : l - 1;
        if (edge_l && poly_[next] > yc) break;
        if (poly_[next] <= yc) {
          l = next;
          edge_l = false;
          continue;
        }
        slope_l = (polx_[next] - polx_[l]) / (poly_[next] - poly_[l]);
        edge_l = true;
        break;
      }
      if (!edge_r || !edge_l) continue;
      // The cell is convex and the rectangle too: clipping the span is clipping the cell.
      const double xl = std::max(polx_[l] + (yc - poly_[l]) * slope_l, 0.0);
      const double xr = std::min(polx_[r] + (yc - poly_[r]) * slope_r, width);
      if (!(xl < xr)) continue;
      double m0 = 0.0, m1 = 0.0, m2 = 0.0;
      integrate_span(im.density + static_cast<std::size_t>(j) * im.width, im.width, xl, xr, px, m0, m1, m2);
      const double dy = yc - py;
      mass += m0;
      mx += m1;
      my += dy * m0;
      energy += m2 + dy * dy * m0;
    }
    out.mass(s) = mass;
    if (mass > 0.0) {
      out.centroids(s, 0) = px + mx / mass;
      out.centroids(s, 1) = py + my / mass;
    }
    return energy;
  }

  // The least integer >= v, clamped to [0, hi]. Not std::ceil: without SSE4.1 that is a
  // library call, and this runs per cell and per span.
  static int ceil_in(double v, int hi) {
    if (!(v > 0.0)) return 0;
    if (v >= hi) return hi;
    const int i = static_cast<int>(v);
    return i < v ? i + 1 : i;
  }

  // ∫ρ, ∫ρu and ∫ρu² over x in [xl, xr] of one row, u = x − px, exactly for the piecewise
  // constant ρ. Why per pixel and not Secord's prefix sums: the energy is a small difference
  // of large prefix moments (x² ~ 1e6 against cell radii² ~ 10), and the cancellation would
  // swamp the last iterations' energy decrease; moments about the stipple lose nothing, and
  // need no per-pixel tables (a 2^28-pixel image would need 6 GB of them).
  static void integrate_span(const float* row, int width, double xl, double xr, double px, double& m0, double& m1,
                             double& m2) {
    const int k0 = std::min(static_cast<int>(xl), width - 1);  // xl >= 0: truncation is floor
    const int k1 = std::max(std::min(ceil_in(xr, width) - 1, width - 1), k0);
    auto piece = [&](double rho, double a, double b) {
      // ∫_a^b u du = (b − a)(a + b)/2 and ∫_a^b u² du = (b − a)(a² + ab + b²)/3, in forms that
      // do not cancel.
      const double w = rho * (b - a);
      m0 += w;
      m1 += w * 0.5 * (a + b);
      m2 += w * (a * a + a * b + b * b) * kThird;
    };
    if (k0 == k1) {
      piece(row[k0], xl - px, xr - px);
      return;
    }
    piece(row[k0], xl - px, (k0 + 1) - px);
    // Whole pixels [u, u + 1]: ∫1 = 1, ∫u = u + 1/2, ∫u² = u² + u + 1/3; the constant terms
    // are added once after the loop.
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (int k = k0 + 1; k < k1; ++k) {
      const double rho = row[k], u = k - px;
      s0 += rho;
      s1 += rho * u;
      s2 += rho * u * u;
    }
    m0 += s0;
    m1 += s1 + 0.5 * s0;
    m2 += s2 + s1 + kThird * s0;
    piece(row[k1], k1 - px, xr - px);
  }

  Dt dt_;
  bool built_ = false;            // dt_ triangulates the stipples of the last build
  std::array<double, 4> box_{};   // x0, y0, x1, y1 the guards were placed for
  std::vector<Dt::Edge> flips_;
  std::vector<char> needs_flip_;       // per edge of the first flip list
  std::vector<char> flipped_;          // per face (by its info()): flipped since the list was made
  std::vector<Dt::Face_handle> faces_, finite_faces_;
  std::vector<Dt::Vertex_handle> vertex_of_;
  std::vector<double> ccx_, ccy_;
  std::vector<double> cell_energy_;  // per stipple, of the last build
};

// Seeds the nudge stream apart from the sampling stream, so that the two never repeat.
DeterministicRandom nudge_random(std::uint64_t seed) { return DeterministicRandom(seed ^ 0x9e3779b97f4a7c15ULL); }

// A relaxation in progress. Works on the stipples in Hilbert order (see hilbert_order) and
// reports them in the caller's order.
class Relaxation {
 public:
  Relaxation(const Image& im, const Points2& start, std::uint64_t seed, int threads)
      : im_(im), order_(hilbert_order(start)), rng_(nudge_random(seed)), threads_(threads) {
    pts_.resize(start.rows(), 2);
    for (Eigen::Index i = 0; i < start.rows(); ++i) pts_.row(i) = start.row(order_[static_cast<std::size_t>(i)]);
  }

  double step() {
    if (!cells_current_) builder_.build(im_, pts_, rng_, cells_, threads_);
    energy_.push_back(cells_.energy);
    const double moved2 = (cells_.centroids - pts_).rowwise().squaredNorm().maxCoeff();
    pts_.swap(cells_.centroids);
    cells_current_ = false;
    ++iterations_run_;
    return std::sqrt(moved2);
  }

  StippleResult result() {
    if (!cells_current_) builder_.build(im_, pts_, rng_, cells_, threads_);
    cells_current_ = true;  // the next step starts from these cells
    StippleResult r;
    r.energy = energy_;
    r.energy.push_back(cells_.energy);
    r.iterations_run = iterations_run_;
    const Eigen::Index n = pts_.rows();
    r.points.resize(n, 2);
    r.mass.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Index k = order_[static_cast<std::size_t>(i)];
      r.points.row(k) = cells_.points.row(i);
      r.mass(k) = cells_.mass(i);
    }
    return r;
  }

 private:
  Image im_;
  std::vector<int> order_;
  DeterministicRandom rng_;
  int threads_;  // resolved (>= 1)
  Points2 pts_;
  CellBuilder builder_;
  StippleCells cells_;         // of pts_ when cells_current_
  bool cells_current_ = false;
  std::vector<double> energy_;
  int iterations_run_ = 0;
};

StippleResult relax(const Image& im, const Points2& start, const StippleSettings& s) {
  Relaxation r(im, start, s.seed, draw_detail::thread_count(DrawSettings{s.threads}));
  for (int it = 0; it < s.iterations; ++it) {
    throw_if_cancelled();
    const double moved = r.step();
    if (s.stop_when_moved_below > 0.0 && moved < s.stop_when_moved_below) break;
  }
  // One more diagram: the energy after the last move and the mass of the final cells.
  return r.result();
}

}  // namespace

struct StippleRelaxation::Impl {
  Impl(const float* density, int width, int height, const Points2& start, std::uint64_t seed, int threads)
      : checked(checked_image(density, width, height)),  // before reading width · height floats
        owned(density, density + static_cast<std::size_t>(width) * height),
        relaxation(Image{owned.data(), width, height, checked.total}, start, seed, threads) {}
  Image checked;
  std::vector<float> owned;
  Relaxation relaxation;
};

StippleRelaxation::StippleRelaxation(const float* density, int width, int height, const Points2& start,
                                     std::uint64_t seed, int threads) {
  check_points(start);
  const int resolved = draw_detail::thread_count(DrawSettings{threads});
  impl_ = std::make_unique<Impl>(density, width, height, start, seed, resolved);
}
StippleRelaxation::~StippleRelaxation() = default;
StippleRelaxation::StippleRelaxation(StippleRelaxation&&) noexcept = default;
StippleRelaxation& StippleRelaxation::operator=(StippleRelaxation&&) noexcept = default;
double StippleRelaxation::step() { return impl_->relaxation.step(); }
StippleResult StippleRelaxation::result() { return impl_->relaxation.result(); }

StippleResult weighted_voronoi_stipples(const float* density, int width, int height, int count,
                                        const StippleSettings& s) {
  const Image im = checked_image(density, width, height);
  check_settings(s);
  if (count < 1 || count > kMaxStipples) {
    throw std::invalid_argument("weighted Voronoi stipples: count must be in [1, 10000000], got " +
                                std::to_string(count));
  }
  DeterministicRandom rng(s.seed);
  return relax(im, sample_density(im, count, rng), s);
}

StippleResult relax_weighted_voronoi(const float* density, int width, int height, const Points2& start,
                                     const StippleSettings& s) {
  const Image im = checked_image(density, width, height);
  check_settings(s);
  check_points(start);
  return relax(im, start, s);
}

StippleCells weighted_voronoi_cells(const float* density, int width, int height, const Points2& points,
                                    std::uint64_t seed, int threads) {
  const Image im = checked_image(density, width, height);
  check_points(points);
  const int resolved = draw_detail::thread_count(DrawSettings{threads});
  const std::vector<int> order = hilbert_order(points);
  const Eigen::Index n = points.rows();
  Points2 pts(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) pts.row(i) = points.row(order[static_cast<std::size_t>(i)]);
  DeterministicRandom rng = nudge_random(seed);
  StippleCells sorted;
  CellBuilder builder;
  builder.build(im, pts, rng, sorted, resolved);
  StippleCells cells;
  cells.points.resize(n, 2);
  cells.centroids.resize(n, 2);
  cells.mass.resize(n);
  cells.energy = sorted.energy;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index k = order[static_cast<std::size_t>(i)];
    cells.points.row(k) = sorted.points.row(i);
    cells.centroids.row(k) = sorted.centroids.row(i);
    cells.mass(k) = sorted.mass(i);
  }
  return cells;
}

}  // namespace livecanvas
