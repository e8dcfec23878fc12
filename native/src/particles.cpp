#include "livecanvas/particles.h"

#include "livecanvas/deterministic_random.h"

#include "check_mesh.h"
#include "parallel_tiles.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

// carried_stamps (BRUSH's stamps) gives the positions map_particles gives, to the bit.
#include "no_fused_multiply_add.h"

namespace livecanvas {
namespace {

using mesh_detail::check_mesh;

constexpr std::int64_t kMaxParticles = 50'000'000;

void check_count(std::int64_t count) {
  if (count < 0 || count > kMaxParticles)
    throw std::invalid_argument("particle count must be between 0 and " + std::to_string(kMaxParticles) + ", not " +
                                std::to_string(count));
}

double triangle_area(const Points2& V, const Triangles3& F, Eigen::Index t) {
  const Eigen::RowVector2d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
  return 0.5 * std::abs((b(0) - a(0)) * (c(1) - a(1)) - (b(1) - a(1)) * (c(0) - a(0)));
}

void resize(Particles& p, Eigen::Index n) {
  p.triangle.resize(n);
  p.barycentric.resize(n, 3);
  p.random.resize(n, kAttributeCount);
}

void copy_particle(const Particles& from, Eigen::Index i, Particles& to, Eigen::Index k) {
  to.triangle(k) = from.triangle(i);
  to.barycentric.row(k) = from.barycentric.row(i);
  to.random.row(k) = from.random.row(i);
}

void fill_attributes(DeterministicRandom& random, Particles& p, Eigen::Index k) {
  for (int a = 0; a < kAttributeCount; ++a) p.random(k, a) = static_cast<float>(random.uniform());
}

Eigen::RowVector2d position(const Points2& V, const Triangles3& F, const Particles& p, Eigen::Index k) {
  const int t = p.triangle(k);
  return p.barycentric(k, 0) * V.row(F(t, 0)) + p.barycentric(k, 1) * V.row(F(t, 1)) + p.barycentric(k, 2) * V.row(F(t, 2));
}

constexpr int kMaxGridSide = 2048;

// Uniform cells over a bounding box, each listing the items whose box touches it.
struct Grid {
  double x0 = 0, y0 = 0, cell = 1;
  int nx = 1, ny = 1;
  std::vector<int> start, items;
  // Clamped as doubles, then converted: far-off values (a mesh 1e150 across) must not overflow,
  // and NaN (inf − inf on a mesh spanning ±1e308) goes to the first cell.
  static int cell_index(double v, int n) { return v >= 0.0 ? static_cast<int>(std::min(std::floor(v), n - 1.0)) : 0; }
  int cx(double x) const { return cell_index((x - x0) / cell, nx); }
  int cy(double y) const { return cell_index((y - y0) / cell, ny); }
};

// Bins boxes [lo, hi] into a grid of about `cells` cells (a counting sort: items stay in index
// order within a cell, so every search below visits them deterministically).
Grid bin_boxes(const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>& boxes, double cell, Eigen::RowVector4d bounds) {
  Grid g;
  g.x0 = bounds(0);
  g.y0 = bounds(1);
  g.cell = cell > 0 ? cell : 1.0;
  // At most kMaxGridSide cells a side: a sliver of a mesh spanning a huge box asked for 16384²
  // of them (1 GB of counts; found by fuzz_meshes). Larger cells only put more items in each:
  // the searches look at the neighbouring cells, which still cover their reach.
  const double width = bounds(2) - bounds(0), height = bounds(3) - bounds(1);
  g.cell = std::max(g.cell, std::max(width, height) / kMaxGridSide);
  if (!std::isfinite(g.cell)) g.cell = 1.0;  // a box too large for doubles: cell_index() keeps every item in range
  g.nx = Grid::cell_index(std::ceil(width / g.cell), kMaxGridSide) + 1;
  g.ny = Grid::cell_index(std::ceil(height / g.cell), kMaxGridSide) + 1;
  std::vector<int> count(static_cast<std::size_t>(g.nx) * g.ny + 1, 0);
  auto each_cell = [&](Eigen::Index i, auto&& fn) {
    for (int y = g.cy(boxes(i, 1)); y <= g.cy(boxes(i, 3)); ++y)
      for (int x = g.cx(boxes(i, 0)); x <= g.cx(boxes(i, 2)); ++x) fn(y * g.nx + x);
  };
  for (Eigen::Index i = 0; i < boxes.rows(); ++i) each_cell(i, [&](int c) { ++count[c + 1]; });
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  g.start = count;
  g.items.resize(count.back());
  for (Eigen::Index i = 0; i < boxes.rows(); ++i) each_cell(i, [&](int c) { g.items[count[c]++] = static_cast<int>(i); });
  return g;
}

// Stable counting sort by triangle: mapping then reads the mesh in order instead of jumping
// about it, which is most of its cost. The order of particles means nothing (styles draw them
// in the order of their own `order` attribute). `moved_from`, if given, receives for each
// output particle the index it had before.
Particles sorted_by_triangle(const Particles& p, int triangles, std::vector<Eigen::Index>* moved_from = nullptr) {
  std::vector<Eigen::Index> start(static_cast<std::size_t>(triangles) + 1, 0);
  for (Eigen::Index k = 0; k < p.size(); ++k) ++start[p.triangle(k) + 1];
  for (std::size_t t = 1; t < start.size(); ++t) start[t] += start[t - 1];
  Particles out;
  resize(out, p.size());
  if (moved_from) moved_from->assign(p.size(), 0);
  for (Eigen::Index k = 0; k < p.size(); ++k) {
    const Eigen::Index to = start[p.triangle(k)]++;
    copy_particle(p, k, out, to);
    if (moved_from) (*moved_from)[to] = k;
  }
  return out;
}

}  // namespace

Particles uniform_particles(const Points2& V, const Triangles3& F, std::int64_t count, std::uint64_t seed) {
  check_mesh(V, F, "uniform particles");
  check_count(count);
  std::vector<double> cumulative(F.rows());
  double total = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) cumulative[t] = total += triangle_area(V, F, t);
  if (!(total > 0.0)) throw std::invalid_argument("particles: the mesh has no area to place them on");
  Particles p;
  resize(p, count);
  DeterministicRandom random(seed);
  for (std::int64_t k = 0; k < count; ++k) {
    // Algorithm 3: a triangle with probability ∝ area (zero-area ones have no interval).
    const double pick = random.uniform() * total;
    const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), pick);
    const int t = static_cast<int>(std::min<std::ptrdiff_t>(it - cumulative.begin(), F.rows() - 1));
    // Eq. 3.1–3.2: P = (1 − √r1) A + √r1 (1 − r2) B + √r1 r2 C is uniform over the triangle.
    const double s = std::sqrt(random.uniform()), r2 = random.uniform();
    p.triangle(k) = t;
    p.barycentric.row(k) << 1.0 - s, s * (1.0 - r2), s * r2;
    fill_attributes(random, p, k);
  }
  return sorted_by_triangle(p, static_cast<int>(F.rows()));
}

Particles blue_noise_particles(const Points2& V, const Triangles3& F, std::int64_t count, std::uint64_t seed) {
  check_count(count);
  if (count > kMaxParticles / 4) throw std::invalid_argument("blue-noise particles: at most " + std::to_string(kMaxParticles / 4));
  const Particles candidates = uniform_particles(V, F, 4 * count, seed);
  const Eigen::Index m = candidates.size();
  if (count == 0) return Particles{};
  double area = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) area += triangle_area(V, F, t);
  // Yuksel 2015: r_max is the radius of count disks in hexagonal packing over the area;
  // neighbours within 2 r_max weigh (1 − d / 2r_max)^8, with d clamped below at r_min so that
  // the weights do not reward clumps that elimination will break anyway.
  const double r_max = std::sqrt(area / (2.0 * std::sqrt(3.0) * static_cast<double>(count)));
  const double r_min = r_max * 0.65 * (1.0 - std::pow(static_cast<double>(count) / static_cast<double>(m), 1.5));
  const double reach = 2.0 * r_max;
  Points2 xy(m, 2);
  for (Eigen::Index k = 0; k < m; ++k) xy.row(k) = position(V, F, candidates, k);
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> boxes(m, 4);
  boxes << xy, xy;
  const Eigen::RowVector4d bounds(xy.col(0).minCoeff(), xy.col(1).minCoeff(), xy.col(0).maxCoeff(), xy.col(1).maxCoeff());
  const Grid grid = bin_boxes(boxes, reach, bounds);
  auto neighbours = [&](Eigen::Index i, auto&& fn) {
    const int cx = grid.cx(xy(i, 0)), cy = grid.cy(xy(i, 1));
    for (int y = std::max(0, cy - 1); y <= std::min(grid.ny - 1, cy + 1); ++y)
      for (int x = std::max(0, cx - 1); x <= std::min(grid.nx - 1, cx + 1); ++x) {
        const int c = y * grid.nx + x;
        for (int k = grid.start[c]; k < grid.start[c + 1]; ++k) {
          const int j = grid.items[k];
          if (j == i) continue;
          const double d = (xy.row(i) - xy.row(j)).norm();
          if (d >= reach) continue;
          const double w = 1.0 - std::max(d, r_min) / reach, w2 = w * w, w4 = w2 * w2;
          fn(j, w4 * w4);
        }
      }
  };
  if (!std::isfinite(reach) || !std::isfinite(r_min) || !xy.allFinite()) {
    // A mesh whose size overflows the spacing (found by fuzz_meshes: NaN weights are never equal
    // to themselves, so the elimination below would skip every entry for ever).
    throw std::invalid_argument("blue-noise particles: the mesh is too large for its spacing to be a finite number");
  }
  std::vector<double> weight(m, 0.0);
  for (Eigen::Index i = 0; i < m; ++i) neighbours(i, [&](int, double w) { weight[i] += w; });
  // A max-heap with lazy deletion; ties go to the higher index, so the result is one fixed
  // function of the candidates.
  std::priority_queue<std::pair<double, int>> heap;
  for (Eigen::Index i = 0; i < m; ++i) heap.emplace(weight[i], static_cast<int>(i));
  std::vector<char> alive(m, 1);
  for (Eigen::Index left = m; left > count && !heap.empty();) {
    const auto [w, i] = heap.top();
    heap.pop();
    if (!alive[i] || w != weight[i]) continue;
    alive[i] = 0;
    --left;
    neighbours(i, [&](int j, double wij) {
      if (!alive[j]) return;
      weight[j] -= wij;
      heap.emplace(weight[j], j);
    });
  }
  Particles out;
  resize(out, count);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < m; ++i)
    if (alive[i]) copy_particle(candidates, i, out, k++);
  return out;
}

Particles select_by_tone(const Particles& particles, const Eigen::VectorXf& darkness, double coverage) {
  if (darkness.size() != particles.size())
    throw std::invalid_argument("select by tone: need one darkness per particle (" + std::to_string(particles.size()) +
                                "), got " + std::to_string(darkness.size()));
  if (!(coverage > 0.0 && coverage < 1.0)) throw std::invalid_argument("select by tone: coverage must be in (0, 1)");
  if (!darkness.allFinite()) throw std::invalid_argument("select by tone: a darkness value is not finite");
  const double full = std::log1p(-coverage);
  Particles out;
  resize(out, particles.size());
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < particles.size(); ++i) {
    const double t = std::clamp(static_cast<double>(darkness(i)), 0.0, 1.0);
    const double keep = std::log1p(-coverage * t) / full;
    if (particles.random(i, kKeep) < keep) copy_particle(particles, i, out, k++);
  }
  out.triangle.conservativeResize(k);
  out.barycentric.conservativeResize(k, 3);
  out.random.conservativeResize(k, kAttributeCount);
  return out;
}

namespace {

// locate_points, its refusals beginning with `what` (the name of the function called).
LocatedPoints locate_points_for(const Points2& layout, const Triangles3& F, const Points2& points, int threads,
                                const std::string& what) {
  check_mesh(layout, F, what.c_str());
  if (!points.allFinite()) throw std::invalid_argument(what + ": a point is not finite");
  if (points.rows() > kMaxParticles) throw std::invalid_argument(what + ": too many points");
  const int thread_count = draw_detail::thread_count(DrawSettings{threads});
  LocatedPoints out;
  if (F.rows() == 0 || points.rows() == 0) return out;
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> boxes(F.rows(), 4);
  double mean_side = 0.0;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const Eigen::RowVector2d a = layout.row(F(t, 0)), b = layout.row(F(t, 1)), c = layout.row(F(t, 2));
    boxes.row(t) << a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c);
    mean_side += (boxes(t, 2) - boxes(t, 0)) + (boxes(t, 3) - boxes(t, 1));
  }
  mean_side /= 2.0 * static_cast<double>(F.rows());
  const Eigen::RowVector4d bounds(boxes.col(0).minCoeff(), boxes.col(1).minCoeff(), boxes.col(2).maxCoeff(),
                                  boxes.col(3).maxCoeff());
  const Grid grid = bin_boxes(boxes, std::max(mean_side, 1e-12), bounds);
  // Runs of points are located in parallel, each into its own list, and joined in point order.
  struct Found {
    int point, triangle;
    double u, v;
  };
  const std::size_t count = static_cast<std::size_t>(points.rows()), chunk = 16384;
  auto locate_run = [&](std::size_t begin, std::size_t end, std::vector<Found>& found) {
    found.reserve(end - begin);
    for (std::size_t i = begin; i < end; ++i) {
      const Eigen::Index p = static_cast<Eigen::Index>(i);
      const double px = points(p, 0), py = points(p, 1);
      if (px < bounds(0) || px > bounds(2) || py < bounds(1) || py > bounds(3)) continue;
      const int c = grid.cy(py) * grid.nx + grid.cx(px);
      for (int e = grid.start[c]; e < grid.start[c + 1]; ++e) {
        const int t = grid.items[e];
        const Eigen::RowVector2d a = layout.row(F(t, 0)), b = layout.row(F(t, 1)), d = layout.row(F(t, 2));
        const double det = (b(0) - a(0)) * (d(1) - a(1)) - (b(1) - a(1)) * (d(0) - a(0));
        if (det == 0.0) continue;
        const double u = ((px - a(0)) * (d(1) - a(1)) - (py - a(1)) * (d(0) - a(0))) / det;
        const double v = ((b(0) - a(0)) * (py - a(1)) - (b(1) - a(1)) * (px - a(0))) / det;
        const double tol = -1e-12;  // a point on a shared edge belongs to the first triangle found
        if (u < tol || v < tol || u + v > 1.0 - tol) continue;
        found.push_back({static_cast<int>(i), t, u, v});
        break;
      }
    }
  };
  const auto runs = draw_detail::parallel_lists<Found>(count, chunk, thread_count, locate_run);
  const std::size_t total = draw_detail::total_size(runs);
  out.point.resize(static_cast<Eigen::Index>(total));
  out.triangle.resize(static_cast<Eigen::Index>(total));
  out.barycentric.resize(static_cast<Eigen::Index>(total), 3);
  Eigen::Index k = 0;
  for (const auto& run : runs)
    for (const Found& f : run) {
      out.point(k) = f.point;
      out.triangle(k) = f.triangle;
      out.barycentric.row(k) << 1.0 - f.u - f.v, f.u, f.v;
      ++k;
    }
  return out;
}

}  // namespace

LocatedPoints locate_points(const Points2& layout, const Triangles3& F, const Points2& points, int threads) {
  return locate_points_for(layout, F, points, threads, "locate points");
}

Particles locate_particles(const Points2& layout, const Triangles3& F, const Points2& points, std::uint64_t seed,
                           Eigen::VectorXi* source) {
  const LocatedPoints located = locate_points_for(layout, F, points, 0, "locate particles");
  const Eigen::Index k = located.point.size();
  Particles out;
  resize(out, k);
  out.triangle = located.triangle;
  out.barycentric = located.barycentric;
  // The random attributes drawn in point order, as when the points were located one by one.
  DeterministicRandom random(seed);
  for (Eigen::Index j = 0; j < k; ++j) fill_attributes(random, out, j);
  std::vector<Eigen::Index> moved_from;
  Particles sorted = sorted_by_triangle(out, static_cast<int>(F.rows()), &moved_from);
  if (source) {
    source->resize(k);
    for (Eigen::Index j = 0; j < k; ++j) (*source)(j) = located.point(moved_from[j]);
  }
  return sorted;
}

namespace {

// positions[k] = the barycentric image of particle at(k), for k < count, of `particles`.
// Each index is checked as it is read, once, and positions is only written when all are
// good: the arrays may be a caller's numpy buffers read with the GIL released, where a value
// checked in one pass could have changed by the next.
template <class At>
void map_checked(const Points2& V, const Triangles3& F, const int* tri, const double* bary, Eigen::Index particles,
                 Eigen::Index count, At at, Points2& positions) {
  mesh_detail::check_triangles(V.rows(), F, "map particles");
  Points2 mapped(count, 2);
  const int* f = F.data();
  const double* v = V.data();
  double* out = mapped.data();
  // One pass, three gathers per particle: the cost of reading the particles.
  for (Eigen::Index k = 0; k < count; ++k) {
    const Eigen::Index j = at(k);
    if (j < 0 || j >= particles)
      throw std::invalid_argument("map particles: index " + std::to_string(j) + " is out of range for " +
                                  std::to_string(particles) + " particles");
    const int t = tri[j];
    if (t < 0 || t >= F.rows())
      throw std::invalid_argument("map particles: particle " + std::to_string(j) + " names triangle " + std::to_string(t) +
                                  " of a mesh with " + std::to_string(F.rows()));
    const int* c = f + 3 * t;
    const double* w = bary + 3 * j;
    const double *a = v + 2 * c[0], *b = v + 2 * c[1], *d = v + 2 * c[2];
    out[2 * k] = w[0] * a[0] + w[1] * b[0] + w[2] * d[0];
    out[2 * k + 1] = w[0] * a[1] + w[1] * b[1] + w[2] * d[1];
  }
  positions.swap(mapped);
}

using BarycentricRef = Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>;

// map_checked reads the rows as one contiguous array.
void check_contiguous(const BarycentricRef& barycentric) {
  if (barycentric.rows() > 0 && barycentric.outerStride() != 3)
    throw std::invalid_argument("map particles: the barycentric rows must be one contiguous array");
}

}  // namespace

void map_particles(const Points2& V, const Triangles3& F, const Particles& particles, Points2& positions) {
  const Eigen::Index n = particles.size();
  if (particles.barycentric.rows() != n) throw std::invalid_argument("map particles: barycentric rows do not match");
  map_checked(V, F, particles.triangle.data(), particles.barycentric.data(), n, n, [](Eigen::Index k) { return k; }, positions);
}

void map_particle_arrays(const Points2& V, const Triangles3& F, const Eigen::Ref<const Eigen::VectorXi>& triangle,
                         const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& barycentric,
                         Points2& positions) {
  const Eigen::Index n = triangle.size();
  if (barycentric.rows() != n) throw std::invalid_argument("map particles: barycentric rows do not match");
  check_contiguous(barycentric);
  map_checked(V, F, triangle.data(), barycentric.data(), n, n, [](Eigen::Index k) { return k; }, positions);
}

void map_particle_subset(const Points2& V, const Triangles3& F, const Eigen::Ref<const Eigen::VectorXi>& triangle,
                         const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& barycentric,
                         const Eigen::Ref<const Eigen::VectorXi>& indices, Points2& positions) {
  const Eigen::Index n = triangle.size();
  if (barycentric.rows() != n) throw std::invalid_argument("map particles: barycentric rows do not match");
  check_contiguous(barycentric);
  const int* idx = indices.data();
  map_checked(V, F, triangle.data(), barycentric.data(), n, indices.size(), [idx](Eigen::Index k) { return idx[k]; },
              positions);
}

Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> triangle_jacobians(const Points2& rest, const Points2& deformed,
                                                                             const Triangles3& F) {
  if (rest.rows() != deformed.rows()) throw std::invalid_argument("triangle jacobians: rest and deformed vertex counts differ");
  check_mesh(rest, F, "triangle jacobians");
  mesh_detail::check_vertices(deformed, "triangle jacobians", "deformed vertex");
  Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> J(F.rows(), 4);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    Eigen::Matrix2d R, D;
    R.col(0) = (rest.row(F(t, 1)) - rest.row(F(t, 0))).transpose();
    R.col(1) = (rest.row(F(t, 2)) - rest.row(F(t, 0))).transpose();
    D.col(0) = (deformed.row(F(t, 1)) - deformed.row(F(t, 0))).transpose();
    D.col(1) = (deformed.row(F(t, 2)) - deformed.row(F(t, 0))).transpose();
    const double det = R.determinant();
    const double scale = R.cwiseAbs().maxCoeff();
    if (std::abs(det) <= 1e-14 * scale * scale) {
      J.row(t) << 1, 0, 0, 1;
      continue;
    }
    const Eigen::Matrix2d A = D * R.inverse();
    J.row(t) << A(0, 0), A(0, 1), A(1, 0), A(1, 1);
  }
  return J;
}

}  // namespace livecanvas
