#include "livecanvas/arap.h"

#include "check_mesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace livecanvas {
namespace {

// Relative coordinates of v2 in the frame of edge v0 → v1 (eq. 3.9), ⊥ = 90° anti-clockwise.
Eigen::Vector2d relative(const Eigen::Vector2d& v0, const Eigen::Vector2d& v1, const Eigen::Vector2d& v2) {
  const Eigen::Vector2d e = v1 - v0, d = v2 - v0, perp(-e(1), e(0));
  return Eigen::Vector2d(d.dot(e), d.dot(perp)) / e.squaredNorm();
}

[[noreturn]] void unheld(const char* step) {
  throw std::invalid_argument(std::string("ARAP ") + step +
                              ": part of the mesh is not held by any handle (each separate piece of the mesh "
                              "needs a handle, and a piece needs two handle vertices to fix its rotation)");
}

template <typename Scalar>
void factor(const Eigen::SparseMatrix<Scalar>& m, std::shared_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<Scalar>>>& out,
            const char* step) {
  out = std::make_shared<Eigen::SimplicialLDLT<Eigen::SparseMatrix<Scalar>>>(m);
  if (out->info() != Eigen::Success) unheld(step);
  // A semi-definite matrix factors "successfully" with zero pivots; those mean a part of the
  // mesh that no handle holds in place.
  const Eigen::VectorXd d = out->vectorD().real();  // vectorD() returns a temporary
  if (d.size() && !(d.minCoeff() > 1e-12 * std::max(1.0, d.cwiseAbs().maxCoeff()))) unheld(step);
}

// The sparsity of both systems: free vertex i couples with free vertex j when they share a
// triangle edge (and with itself). Entries are found by binary search in sorted rows and
// summed in place, so assembly is one pass over the triangles.
struct Pattern {
  std::vector<int> start;    // #rows + 1
  std::vector<int> column;   // sorted within each row
  int find(int row, int col) const {
    const auto first = column.begin() + start[row], last = column.begin() + start[row + 1];
    return static_cast<int>(std::lower_bound(first, last, col) - column.begin());
  }
};

Pattern pattern(const Triangles3& T, const std::vector<int>& row_of, const std::vector<int>& col_of, int rows, bool diagonal) {
  std::vector<std::vector<int>> cols(rows);
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int r = row_of[T(t, a)], c = col_of[T(t, b)];
        if (r >= 0 && c >= 0 && (a != b || diagonal)) cols[r].push_back(c);
      }
  Pattern p;
  p.start.push_back(0);
  for (auto& row : cols) {
    std::sort(row.begin(), row.end());
    row.erase(std::unique(row.begin(), row.end()), row.end());
    p.column.insert(p.column.end(), row.begin(), row.end());
    p.start.push_back(static_cast<int>(p.column.size()));
  }
  return p;
}

// A compressed row matrix as an Eigen matrix: Eigen is column-major, so store the transpose
// (for the Hermitian G' that is its conjugate; callers pass conjugated values).
template <typename Scalar>
Eigen::SparseMatrix<Scalar> to_sparse(const Pattern& p, const std::vector<Scalar>& values, int rows, int cols) {
  Eigen::SparseMatrix<Scalar> m(cols, rows);  // column r of m = row r of the matrix
  m.reserve(static_cast<Eigen::Index>(values.size()));
  std::vector<Eigen::Triplet<Scalar>> triplets;
  triplets.reserve(values.size());
  for (int r = 0; r < rows; ++r)
    for (int k = p.start[r]; k < p.start[r + 1]; ++k) triplets.emplace_back(p.column[k], r, values[k]);
  m.setFromTriplets(triplets.begin(), triplets.end());
  return m;
}

}  // namespace

void arap_precompute(const Points2& V, const Triangles3& F, const std::vector<int>& constrained, ArapData& data,
                     const ArapSettings& settings) {
  const int n = static_cast<int>(V.rows());
  if (settings.max_iterations < 0) throw std::invalid_argument("ARAP: max_iterations must not be negative");
  if (!(settings.min_area_ratio > 0.0 && settings.min_area_ratio < 1.0))
    throw std::invalid_argument("ARAP: min_area_ratio must lie strictly between 0 and 1");
  mesh_detail::check_mesh(V, F, "ARAP");
  data = ArapData();
  data.settings = settings;
  data.vertex_count = n;
  data.constrained = constrained;
  data.constrained_of.assign(n, -1);
  for (std::size_t k = 0; k < constrained.size(); ++k) data.constrained_of[constrained[k]] = static_cast<int>(k);
  data.free_of.assign(n, -1);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (data.constrained_of[i] < 0) data.free_of[i] = m++;
  const int c = static_cast<int>(constrained.size());

  // Keep triangles with area; zero-area ones have no shape to preserve.
  const double extent = (V.colwise().maxCoeff() - V.colwise().minCoeff()).maxCoeff();
  std::vector<int> kept;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector2d a = V.row(F(f, 0)), b = V.row(F(f, 1)), d = V.row(F(f, 2));
    const double cross = (b - a)(0) * (d - a)(1) - (b - a)(1) * (d - a)(0);
    if (std::abs(cross) > 1e-14 * extent * extent) kept.push_back(static_cast<int>(f));
  }
  data.skipped_degenerate = static_cast<int>(F.rows()) - static_cast<int>(kept.size());
  data.triangles.resize(kept.size(), 3);
  for (std::size_t k = 0; k < kept.size(); ++k) data.triangles.row(k) = F.row(kept[k]);
  const Triangles3& T = data.triangles;
  const int t_count = static_cast<int>(T.rows());

  const Pattern ff = pattern(T, data.free_of, data.free_of, m, true);
  const Pattern fc = pattern(T, data.free_of, data.constrained_of, m, false);

  // Step 1: per (triangle, corner), r = Σ z_j v_j with z = (−(1−x) + iy, −x − iy, 1) for
  // (v0, v1, v2), and |r|² adds conj(z_j)·z_k to entry (j, k).
  std::vector<Complex> g_ff(ff.column.size()), g_fc(fc.column.size());
  // Step 2b: every triangle edge (i, j) adds |v_i − v_j − e|²: +1 on both diagonals, −1 off.
  std::vector<double> h_ff(ff.column.size()), h_fc(fc.column.size());
  auto add = [&](int vi, int vj, Complex g, double h) {
    const int r = data.free_of[vi];
    if (r < 0) return;
    if (data.free_of[vj] >= 0) {
      const int k = ff.find(r, data.free_of[vj]);
      g_ff[k] += g;
      h_ff[k] += h;
    } else {
      const int k = fc.find(r, data.constrained_of[vj]);
      g_fc[k] += g;
      h_fc[k] += h;
    }
  };
  for (int t = 0; t < t_count; ++t) {
    for (int corner = 0; corner < 3; ++corner) {
      const int v[3] = {T(t, corner), T(t, (corner + 1) % 3), T(t, (corner + 2) % 3)};
      const Eigen::Vector2d r = relative(V.row(v[0]), V.row(v[1]), V.row(v[2]));
      const Complex z[3] = {Complex(-(1.0 - r(0)), r(1)), Complex(-r(0), -r(1)), Complex(1.0, 0.0)};
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) add(v[j], v[k], std::conj(z[j]) * z[k], 0.0);
      const int i = v[0], j = v[1];  // edge corner → corner + 1
      add(i, i, 0.0, 1.0);
      add(j, j, 0.0, 1.0);
      add(i, j, 0.0, -1.0);
      add(j, i, 0.0, -1.0);
    }
  }
  // Row-major storage of a Hermitian matrix read as column-major is its conjugate.
  for (Complex& g : g_ff) g = std::conj(g);
  factor(to_sparse(ff, g_ff, m, m), data.step1, "step 1");
  data.step1_b = Eigen::SparseMatrix<Complex>(to_sparse(fc, g_fc, m, c).transpose());

  // Step 2a. The fit (eq. 3.19–3.21): v0f = w0..1, v1f = w2..3, v2f = (1−x)v0f + x v1f + y⊥(v1f − v0f).
  data.rel.resize(t_count, 2);
  data.fit_shrink.resize(t_count);
  data.rest_length.resize(t_count);
  for (int t = 0; t < t_count; ++t) {
    const Eigen::Vector2d r = relative(V.row(T(t, 0)), V.row(T(t, 1)), V.row(T(t, 2)));
    const double x = r(0), y = r(1);
    data.rel.row(t) << x, y;
    data.fit_shrink(t) = 1.0 / (1.0 + (1 - x) * (1 - x) + x * x + 2 * y * y);
    data.rest_length(t) = (V.row(T(t, 1)) - V.row(T(t, 0))).norm();
  }
  factor(to_sparse(ff, h_ff, m, m), data.step2, "step 2");
  data.step2_d = Eigen::SparseMatrix<double>(to_sparse(fc, h_fc, m, c).transpose());

  if (!settings.fold_free) return;
  data.rest_gradient.resize(t_count, 6);
  data.rest_area.resize(t_count);
  std::vector<int> count(n + 1, 0);
  for (int t = 0; t < t_count; ++t) {
    const Eigen::Vector2d p[3] = {V.row(T(t, 0)), V.row(T(t, 1)), V.row(T(t, 2))};
    // ∇λ_k = (p_{k+2} − p_{k+1})⊥ / 2A with A signed, whichever way the triangle is wound.
    const double twice = (p[1] - p[0])(0) * (p[2] - p[0])(1) - (p[1] - p[0])(1) * (p[2] - p[0])(0);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d e = p[(k + 2) % 3] - p[(k + 1) % 3];
      data.rest_gradient(t, 2 * k) = -e(1) / twice;
      data.rest_gradient(t, 2 * k + 1) = e(0) / twice;
      ++count[T(t, k) + 1];
    }
    data.rest_area(t) = 0.5 * std::abs(twice);
    if (data.free_of[T(t, 0)] >= 0 || data.free_of[T(t, 1)] >= 0 || data.free_of[T(t, 2)] >= 0)
      data.repair_triangles.push_back(t);
  }
  for (int v = 0; v < n; ++v) count[v + 1] += count[v];
  data.vertex_triangle_first = count;
  data.vertex_triangles.assign(count[n], 0);
  for (int t = 0; t < t_count; ++t)
    for (int k = 0; k < 3; ++k) data.vertex_triangles[count[T(t, k)]++] = t;
}

namespace {

// More groups than this always read less through the factor.
constexpr int kMaxResponseGroups = 64;

// Per-thread scratch for the per-frame solve, only ever growing: the host's allocator
// (jemalloc, in Blender) hands large freed blocks back to the OS quickly, so fresh temporaries
// every frame would be paid for in page faults.
struct SolveScratch {
  Eigen::VectorXcd cz, b1, f1, b2, f2;
};

SolveScratch& scratch() {
  thread_local SolveScratch s;
  return s;
}

inline Complex conj_value(Complex z) { return std::conj(z); }
inline double conj_value(double x) { return x; }

// x = A⁻¹ x in place for A = Pᵀ L D Lᴴ P as SimplicialLDLT factored it (L unit lower, stored
// strictly below the diagonal). The values are complex even for the real step-2 factor: x and
// y ride as x + iy, so one pass over L solves both (Eigen's own solve walks L once per column,
// and the solve is bound by reading L from memory).
template <typename Scalar>
void ldlt_solve_in_place(const Eigen::SimplicialLDLT<Eigen::SparseMatrix<Scalar>>& f, Eigen::VectorXcd& x,
                         Eigen::VectorXcd& work) {
  const auto& L = f.matrixL().nestedExpression();
  const auto* start = L.outerIndexPtr();
  const auto* row = L.innerIndexPtr();
  const Scalar* value = L.valuePtr();
  const auto& D = f.vectorD();
  const Eigen::Index n = L.cols();
  work = f.permutationP() * x;
  for (Eigen::Index j = 0; j < n; ++j) {  // L y = b, column by column
    const Complex yj = work[j];
    for (auto k = start[j]; k < start[j + 1]; ++k) work[row[k]] -= value[k] * yj;
  }
  for (Eigen::Index j = 0; j < n; ++j) work[j] /= std::real(D[j]);  // D is real: A is Hermitian
  for (Eigen::Index j = n - 1; j >= 0; --j) {  // Lᴴ x = y, a dot product per column
    Complex sum = work[j];
    for (auto k = start[j]; k < start[j + 1]; ++k) sum -= conj_value(value[k]) * work[row[k]];
    work[j] = sum;
  }
  x = f.permutationPinv() * work;
}

void check_targets(const ArapData& data, const Points2& targets) {
  if (targets.rows() != static_cast<Eigen::Index>(data.constrained.size()))
    throw std::invalid_argument("ARAP: need " + std::to_string(data.constrained.size()) + " targets, got " + std::to_string(targets.rows()));
  if (!targets.allFinite()) throw std::invalid_argument("ARAP: a target is not finite");
}

void pack_targets(const Points2& targets, SolveScratch& s) {
  s.cz.resize(targets.rows());
  for (Eigen::Index k = 0; k < targets.rows(); ++k) s.cz(k) = Complex(targets(k, 0), targets(k, 1));
}

// The free rows of U from step 1's packed result f (x + iy per free vertex), the constrained
// rows from the targets.
void unpack(const ArapData& data, const Eigen::VectorXcd& f, const Points2& targets, Points2& U) {
  U.resize(data.vertex_count, 2);
  for (int i = 0; i < data.vertex_count; ++i) {
    const int k = data.free_of[i];
    if (k >= 0) U.row(i) << f(k).real(), f(k).imag();
  }
  for (std::size_t k = 0; k < data.constrained.size(); ++k) U.row(data.constrained[k]) = targets.row(k);
}

// Step 1 into U (#V by 2): the free vertices from G' f = −B c, the constrained ones copied.
// Needs s.cz packed from targets.
void step1(const ArapData& data, const Points2& targets, SolveScratch& s, Points2& U) {
  s.b1.noalias() = data.step1_b * s.cz;
  s.b1 = -s.b1;
  ldlt_solve_in_place(*data.step1, s.b1, s.f1);
  unpack(data, s.b1, targets, U);
}

// Step 1 from the precomputed responses to the groups' maps (arap_precompute_affine_response).
void step1_affine(const ArapData& data, const HandleTransforms& T, const Points2& targets, Points2& U) {
  const Eigen::Index n = data.step1_response.cols();
  double c[3 * kMaxResponseGroups][2];  // the coefficients as (re, im)
  for (Eigen::Index g = 0; g < n / 3; ++g)
    for (int b = 0; b < 3; ++b) c[3 * g + b][0] = T(2 * g, b), c[3 * g + b][1] = T(2 * g + 1, b);
  U.resize(data.vertex_count, 2);
  for (int i = 0; i < data.vertex_count; ++i) {
    const int k = data.free_of[i];
    if (k < 0) continue;
    // Complex products written out: std::complex's operator* guards against NaN and blocks
    // vectorisation.
    const double* r = reinterpret_cast<const double*>(data.step1_response.row(k).data());
    double re = 0.0, im = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      re += r[2 * j] * c[j][0] - r[2 * j + 1] * c[j][1];
      im += r[2 * j] * c[j][1] + r[2 * j + 1] * c[j][0];
    }
    U(i, 0) = re;
    U(i, 1) = im;
  }
  for (std::size_t k = 0; k < data.constrained.size(); ++k) U.row(data.constrained[k]) = targets.row(k);
}

// Step 2 (scale adjustment) from the step-1 result in U; the free rows of U are overwritten.
// Needs s.cz packed from the targets.
void scale_adjust(const ArapData& data, SolveScratch& s, Points2& U) {
  const Points2& mid = U;
  const Triangles3& T = data.triangles;
  // Right-hand side L_fᵀ e − D c, accumulated edge by edge from the fitted, rescaled triangles.
  s.b2.noalias() = data.step2_d * s.cz;  // x and y packed as x + iy
  s.b2 = -s.b2;
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    Eigen::Matrix<double, 6, 1> v;
    v << mid(T(t, 0), 0), mid(T(t, 0), 1), mid(T(t, 1), 0), mid(T(t, 1), 1), mid(T(t, 2), 0), mid(T(t, 2), 1);
    const double x = data.rel(t, 0), y = data.rel(t, 1);
    const Eigen::Vector4d w = arap_fit_triangle(x, y, data.fit_shrink(t), v);
    Eigen::Vector2d p[3];
    p[0] << w(0), w(1);
    p[1] << w(2), w(3);
    const Eigen::Vector2d e = p[1] - p[0];
    p[2] = p[0] + x * e + y * Eigen::Vector2d(-e(1), e(0));
    // Congruent to the rest triangle: scale about the centroid to the rest edge length.
    const double length = e.norm();
    const double scale = length > 0.0 ? data.rest_length(t) / length : 1.0;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d d = scale * (p[k] - p[(k + 1) % 3]);
      const Complex edge(d(0), d(1));
      const int fi = data.free_of[T(t, k)], fj = data.free_of[T(t, (k + 1) % 3)];
      if (fi >= 0) s.b2[fi] += edge;
      if (fj >= 0) s.b2[fj] -= edge;
    }
  }
  // x and y are independent (eq. 3.26): solved together, packed, in one pass over the factor.
  ldlt_solve_in_place(*data.step2, s.b2, s.f2);
  for (int i = 0; i < data.vertex_count; ++i) {
    const int k = data.free_of[i];
    if (k >= 0) U.row(i) << s.b2(k).real(), s.b2(k).imag();
  }
}


// The part of the mesh one repair moves: the free vertices within `rings` triangle rings of
// the triangles that need repair, every triangle they touch, and K on them. The rest of the
// mesh keeps the two-step result, so a fold at a joint costs a factorization of its
// neighbourhood instead of the whole mesh's.
struct Neighbourhood {
  std::vector<int> free_of;     // #V: index among the moved vertices, or -1 (held here)
  std::vector<int> vertices;    // moved vertex → mesh vertex
  std::vector<int> triangles;   // the triangles with a moved vertex
  Eigen::SparseMatrix<double> K;  // Σ_t area_t · G_t G_tᵀ on the moved vertices
  std::vector<std::array<int, 9>> slot;  // per triangle, where its 3 by 3 block lives in K (-1: held pair)
  std::shared_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> factor;
  bool whole = false;           // every free vertex of the mesh is moved
};

Neighbourhood neighbourhood(const ArapData& data, const std::vector<int>& seeds, int rings) {
  const Triangles3& T = data.triangles;
  std::vector<int> depth(data.vertex_count, -1), frontier;
  for (const int t : seeds)
    for (int k = 0; k < 3; ++k)
      if (depth[T(t, k)] < 0) depth[T(t, k)] = 0, frontier.push_back(T(t, k));
  for (int ring = 1; ring <= rings && !frontier.empty(); ++ring) {
    std::vector<int> next;
    for (const int v : frontier)
      for (int k = data.vertex_triangle_first[v]; k < data.vertex_triangle_first[v + 1]; ++k) {
        const int t = data.vertex_triangles[k];
        for (int c = 0; c < 3; ++c)
          if (depth[T(t, c)] < 0) depth[T(t, c)] = ring, next.push_back(T(t, c));
      }
    frontier.swap(next);
  }
  Neighbourhood nb;
  nb.free_of.assign(data.vertex_count, -1);
  int free_total = 0;
  for (int v = 0; v < data.vertex_count; ++v) {
    if (data.free_of[v] < 0) continue;
    ++free_total;
    if (depth[v] >= 0) nb.free_of[v] = static_cast<int>(nb.vertices.size()), nb.vertices.push_back(v);
  }
  nb.whole = static_cast<int>(nb.vertices.size()) == free_total;
  for (const int t : data.repair_triangles)
    if (nb.free_of[T(t, 0)] >= 0 || nb.free_of[T(t, 1)] >= 0 || nb.free_of[T(t, 2)] >= 0) nb.triangles.push_back(t);
  Triangles3 local(static_cast<Eigen::Index>(nb.triangles.size()), 3);
  for (std::size_t i = 0; i < nb.triangles.size(); ++i) local.row(static_cast<Eigen::Index>(i)) = T.row(nb.triangles[i]);
  const int m = static_cast<int>(nb.vertices.size());
  const Pattern p = pattern(local, nb.free_of, nb.free_of, m, true);
  std::vector<double> values(p.column.size(), 0.0);
  for (const int t : nb.triangles)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int r = nb.free_of[T(t, a)], c = nb.free_of[T(t, b)];
        if (r < 0 || c < 0) continue;
        values[p.find(r, c)] += data.rest_area(t) * (data.rest_gradient(t, 2 * a) * data.rest_gradient(t, 2 * b) +
                                                     data.rest_gradient(t, 2 * a + 1) * data.rest_gradient(t, 2 * b + 1));
      }
  nb.K = to_sparse(p, values, m, m);  // symmetric: its own transpose
  factor(nb.K, nb.factor, "fold-free repair");
  nb.slot.resize(nb.triangles.size());
  for (std::size_t i = 0; i < nb.triangles.size(); ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) {
        const int r = nb.free_of[T(nb.triangles[i], a)], c = nb.free_of[T(nb.triangles[i], b)];
        int slot = -1;
        if (r >= 0 && c >= 0) {
          const int* first = nb.K.innerIndexPtr() + nb.K.outerIndexPtr()[c];
          const int* last = nb.K.innerIndexPtr() + nb.K.outerIndexPtr()[c + 1];
          slot = static_cast<int>(std::lower_bound(first, last, r) - nb.K.innerIndexPtr());
        }
        nb.slot[i][3 * a + b] = slot;
      }
  return nb;
}

// The fold-free repair (ArapSettings::fold_free), on a neighbourhood's vertices, the rest held:
//   E(u) = Σ_t area_t · ( |J_t(u) − J_t(u⁰)|² + B(χ(det J_t(u))) )
// u⁰ the two-step result. B(c) = (δ/c − 1)² below δ = min_area_ratio and 0 above: C¹, zero on
// every sound triangle, unbounded as c → 0. χ(D) = (D + √(ε² + D²))/2 is positive for every D
// while ε > 0 (an inverted triangle has a finite, steep energy: untangling), and is D itself
// once ε = 0 (the barrier proper, only allowed when no triangle is inverted).
// Each step is u ← u − s·K⁻¹∇E/2 with K the least-squares part's Hessian/2 plus the barrier's
// curvature: a full step undoes the least-squares part exactly, and the barrier's push on a
// few triangles is spread smoothly over their neighbourhood by K⁻¹.
struct Repair {
  const ArapData& data;
  const Neighbourhood& nb;
  const Points2& start;  // u⁰, #V by 2
  double delta;
  double eps = 0.0;

  // For D < 0 in the form without cancellation: D + √(ε² + D²) rounds to 0 once ε² is below
  // D²'s rounding, the barrier is then infinite and the line search accepts any step.
  static double chi(double D, double eps) {
    if (!(eps > 0.0)) return D;
    const double r = std::hypot(eps, D);
    return D >= 0.0 ? 0.5 * (D + r) : 0.5 * eps * eps / (r - D);
  }
  // dχ/dD = (1 + D/r)/2, likewise.
  static double chi_slope(double D, double eps) {
    if (!(eps > 0.0)) return 1.0;
    const double r = std::hypot(eps, D);
    return D >= 0.0 ? 0.5 * (1.0 + D / r) : 0.5 * eps * eps / (r * (r - D));
  }

  // J = Σ_k p_k g_kᵀ for the triangle t at positions P.
  Eigen::Matrix2d jacobian(const Points2& P, int t) const {
    Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
    for (int k = 0; k < 3; ++k) {
      const int v = data.triangles(t, k);
      const Eigen::Vector2d g(data.rest_gradient(t, 2 * k), data.rest_gradient(t, 2 * k + 1));
      J += P.row(v).transpose() * g.transpose();
    }
    return J;
  }

  // E(P); with grad, also ∇E on the moved vertices packed as x + iy. Infinite where the barrier
  // is hard (ε = 0) and some triangle has lost its area.
  // With weight (per neighbourhood triangle), also each triangle's barrier curvature as an
  // isotropic weight w (0 when not pushed): the step's metric adds area·w·G Gᵀ,
  // w = β''(D)·|J|²/2 for β(D) = B(χ(D)), an isotropic stand-in for the rank-one β''·cof cofᵀ
  // that keeps x and y apart (one real matrix, both coordinates in one solve).
  double energy(const Points2& P, Eigen::VectorXcd* grad, std::vector<double>* weight = nullptr) const {
    if (grad) grad->setZero(static_cast<Eigen::Index>(nb.vertices.size()));
    if (weight) weight->assign(nb.triangles.size(), 0.0);
    double total = 0.0;
    for (std::size_t me = 0; me < nb.triangles.size(); ++me) {
      const int t = nb.triangles[me];
      const Eigen::Matrix2d J = jacobian(P, t);
      const Eigen::Matrix2d dJ = J - jacobian(start, t);
      const double D = J.determinant(), c = chi(D, eps);
      if (!(c > 0.0)) return std::numeric_limits<double>::infinity();
      const double a = data.rest_area(t), q = delta / c - 1.0;
      const bool pushed = c < delta;
      total += a * (dJ.squaredNorm() + (pushed ? q * q : 0.0));
      if (!grad) continue;
      Eigen::Matrix2d dE = 2.0 * dJ;  // ∂E_t/∂J, per unit area
      if (pushed) {
        const double dc = chi_slope(D, eps);
        Eigen::Matrix2d cofactor;  // ∂det J/∂J
        cofactor << J(1, 1), -J(1, 0), -J(0, 1), J(0, 0);
        dE += (2.0 * q * (-delta / (c * c)) * dc) * cofactor;
        if (weight) (*weight)[me] = 0.5 * (2.0 * delta / (c * c * c)) * (3.0 * delta / c - 2.0) * dc * dc * J.squaredNorm();
      }
      dE *= a;
      for (int k = 0; k < 3; ++k) {
        const int f = nb.free_of[data.triangles(t, k)];
        if (f < 0) continue;
        const Eigen::Vector2d g(data.rest_gradient(t, 2 * k), data.rest_gradient(t, 2 * k + 1));
        const Eigen::Vector2d dp = dE * g;
        (*grad)[f] += Complex(dp(0), dp(1));
      }
    }
    return total;
  }

  // The smallest area ratio over the neighbourhood's triangles.
  double smallest_det(const Points2& P) const {
    double smallest = std::numeric_limits<double>::infinity();
    for (const int t : nb.triangles) smallest = std::min(smallest, jacobian(P, t).determinant());
    return smallest;
  }

  // The largest s in (0, 1] for which no triangle's area reaches zero along P + s·dP (all now
  // positive): det(J + s dJ) = det J + s·b + s²·det dJ, b = J00 dJ11 + dJ00 J11 − J01 dJ10 − dJ01 J10.
  double step_bound(const Points2& P, const Points2& dP) const {
    double bound = std::numeric_limits<double>::infinity();
    for (const int t : nb.triangles) {
      const Eigen::Matrix2d J = jacobian(P, t), dJ = jacobian(dP, t);
      const double c = J.determinant(), a = dJ.determinant();
      const double b = J(0, 0) * dJ(1, 1) + dJ(0, 0) * J(1, 1) - J(0, 1) * dJ(1, 0) - dJ(0, 1) * J(1, 0);
      // Smallest positive root of a s² + b s + c, c > 0; roots in the stable form 2c / (−b ∓ √disc).
      double root = std::numeric_limits<double>::infinity();
      const double disc = b * b - 4.0 * a * c;
      if (std::abs(a) <= 1e-14 * (std::abs(b) + c)) {
        if (b < 0.0) root = -c / b;
      } else if (disc >= 0.0) {
        const double r = std::sqrt(disc);
        const double q = -0.5 * (b + (b >= 0.0 ? r : -r));
        for (const double s : {q / a, c / q})
          if (s > 0.0) root = std::min(root, s);
      }
      bound = std::min(bound, root);
    }
    return bound;
  }
};

// Repairs start within nb into U; returns the smallest area ratio reached there.
double repair_in(const ArapData& data, const Neighbourhood& nb, const Points2& start, Points2& U) {
  U = start;
  Repair r{data, nb, start, data.settings.min_area_ratio};
  double smallest = r.smallest_det(U);
  // Untangling while some triangle is inverted, the hard barrier as soon as none is.
  // ε is set so that the most inverted triangle's χ is μ (χ(D, ε) = μ ⟺ ε = 2√(μ(μ − D))):
  // its barrier stays moderate, the energy well conditioned, whatever the fold's depth; μ
  // halves whenever the steps stall (this ε's minimum is near), so the pull to unfold grows.
  double mu = 0.25 * r.delta;
  auto soften = [&](double D) { return D > 0.0 ? 0.0 : 2.0 * std::sqrt(mu * (mu - D)); };
  r.eps = soften(smallest);
  const Eigen::Index m = static_cast<Eigen::Index>(nb.vertices.size());
  Eigen::VectorXcd grad(m), step(m), work(m);
  Points2 dP = Points2::Zero(U.rows(), 2), trial(U.rows(), 2);
  const double extent = (U.colwise().maxCoeff() - U.colwise().minCoeff()).maxCoeff();
  std::vector<double> weight;
  // The metric with the barrier's curvature: same pattern, so the same ordering as nb.factor.
  Eigen::SparseMatrix<double> metric = nb.K;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  solver.analyzePattern(metric);
  double E = r.energy(U, &grad, &weight);
  for (int it = 0; it < data.settings.max_iterations && std::isfinite(E); ++it) {
    std::copy_n(nb.K.valuePtr(), nb.K.nonZeros(), metric.valuePtr());
    bool pushed = false;
    for (std::size_t k = 0; k < weight.size(); ++k) {
      if (weight[k] <= 0.0) continue;
      pushed = true;
      const int t = nb.triangles[k];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
          const int slot = nb.slot[k][3 * a + b];
          if (slot < 0) continue;
          metric.valuePtr()[slot] += data.rest_area(t) * weight[k] *
                                     (data.rest_gradient(t, 2 * a) * data.rest_gradient(t, 2 * b) +
                                      data.rest_gradient(t, 2 * a + 1) * data.rest_gradient(t, 2 * b + 1));
        }
    }
    if (pushed) solver.factorize(metric);  // K plus positive semi-definite terms: still definite
    step = -0.5 * grad;
    ldlt_solve_in_place(pushed ? solver : *nb.factor, step, work);
    for (std::size_t k = 0; k < nb.vertices.size(); ++k) dP.row(nb.vertices[k]) << step(k).real(), step(k).imag();
    double s = r.eps > 0.0 ? 1.0 : std::min(1.0, 0.9 * r.step_bound(U, dP));
    const double slope = std::real(grad.dot(step));  // ∇E · step < 0: the metric is positive definite
    double E_trial = E;
    bool moved = false;
    for (int halving = 0; halving < 40; ++halving, s *= 0.5) {
      trial = U + s * dP;
      E_trial = r.energy(trial, nullptr);
      // A repair moves vertices by less than the drawing's size: a longer step is the metric's
      // rounding at an enormous barrier, not a way out of the fold.
      if (std::isfinite(E_trial) && E_trial <= E + 1e-4 * s * slope &&
          (trial - start).cwiseAbs().maxCoeff() <= extent) {
        moved = true;
        break;
      }
    }
    if (!moved) break;  // no descent left at rounding level
    U = trial;
    const double moved_by = s * dP.cwiseAbs().maxCoeff();
    if (r.eps > 0.0) {
      smallest = r.smallest_det(U);
      // Nothing inverted any more: ε = 0, the barrier proper from here on, never crossed again.
      if (moved_by < 1e-3 * extent) mu *= 0.5;
      // Softer than this, the barrier dwarfs the rest of the energy by twelve orders and the
      // steps are rounding: the fold cannot be undone within this neighbourhood.
      if (mu < 1e-6 * r.delta) break;
      r.eps = soften(smallest);
      E = r.energy(U, &grad, &weight);
      continue;
    }
    // Done when a step moves nothing by more than 1e-5 of the mesh's size (a hundredth of a
    // pixel across a 1000-pixel drawing) or gains less than 0.1 % of the energy: nothing is
    // inverted by then, and the rest of the descent creeps along the barrier.
    const double gained = E - E_trial;
    E = r.energy(U, &grad, &weight);
    if (moved_by < 1e-5 * extent || gained < 1e-3 * E) break;
  }
  return r.smallest_det(U);
}

// Rings of triangles around a fold that the first repair may move; a repair that cannot
// unfold within them (a squash that needs room) tries again with twice as many, up to the
// whole mesh.
constexpr int kFirstRings = 6;

// How many of the repairable triangles have lost their area (det J ≤ 0) at U.
int inverted_count(const ArapData& data, const Points2& U) {
  int count = 0;
  for (const int t : data.repair_triangles) {
    Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
    for (int k = 0; k < 3; ++k)
      J += U.row(data.triangles(t, k)).transpose() *
           Eigen::RowVector2d(data.rest_gradient(t, 2 * k), data.rest_gradient(t, 2 * k + 1));
    if (!(J.determinant() > 0.0)) ++count;
  }
  return count;
}

void repair_folds(const ArapData& data, Points2& U) {
  const double delta = data.settings.min_area_ratio;
  std::vector<int> seeds;
  for (const int t : data.repair_triangles) {
    Eigen::Matrix2d J = Eigen::Matrix2d::Zero();
    for (int k = 0; k < 3; ++k)
      J += U.row(data.triangles(t, k)).transpose() *
           Eigen::RowVector2d(data.rest_gradient(t, 2 * k), data.rest_gradient(t, 2 * k + 1));
    if (!(J.determinant() >= delta)) seeds.push_back(t);
  }
  if (seeds.empty()) return;  // nothing to repair: E and ∇E are zero, U is the minimum
  const Points2 start = U;
  // Where no neighbourhood unfolds everything, the attempt leaving the fewest triangles
  // inverted stands; the two-step result when none improves on it.
  Points2 best = start;
  int best_inverted = inverted_count(data, start);
  for (int rings = kFirstRings;; rings *= 2) {
    const Neighbourhood nb = neighbourhood(data, seeds, rings);
    const double reached = repair_in(data, nb, start, U);
    if (reached > 0.0 && U.allFinite()) return;
    if (U.allFinite()) {
      const int inverted = inverted_count(data, U);
      if (inverted < best_inverted) best = U, best_inverted = inverted;
    }
    if (nb.whole) break;
  }
  U = best;
}

}  // namespace

void arap_solve_scale_free(const ArapData& data, const Points2& targets, Points2& U) {
  check_targets(data, targets);
  SolveScratch& s = scratch();
  pack_targets(targets, s);
  step1(data, targets, s, U);
}

void arap_solve(const ArapData& data, const Points2& targets, Points2& U) {
  check_targets(data, targets);
  SolveScratch& s = scratch();
  pack_targets(targets, s);
  step1(data, targets, s, U);  // U holds the step-1 result until the free rows are overwritten
  scale_adjust(data, s, U);
  if (data.settings.fold_free) repair_folds(data, U);
}

void arap_precompute_affine_response(const Points2& V, const std::vector<int>& first, ArapData& data) {
  if (first.size() < 2 || first.front() != 0 || first.back() != static_cast<int>(data.constrained.size()) ||
      !std::is_sorted(first.begin(), first.end()))
    throw std::invalid_argument("ARAP: group offsets must run from 0 to the constrained count, non-decreasing");
  if (V.rows() != data.vertex_count) throw std::invalid_argument("ARAP: rest vertices do not match the precompute");
  data.group_first.clear();
  data.step1_response.resize(0, 0);
  const int groups = static_cast<int>(first.size()) - 1;
  const Eigen::Index free_count = data.step1->rows();
  // Bytes step 1 reads per frame either way: the response rows, or L twice (value + row index).
  const double response_bytes = 3.0 * groups * free_count * sizeof(Complex);
  const double factor_bytes = 2.0 * data.step1->matrixL().nestedExpression().nonZeros() * (sizeof(Complex) + sizeof(int));
  // No free vertex (every vertex in a handle): nothing to respond (and Eigen's blocks of an
  // empty matrix offset a null pointer; found by fuzz_meshes).
  if (free_count == 0 || groups > kMaxResponseGroups || response_bytes > 0.5 * factor_bytes) return;
  data.step1_response.resize(free_count, 3 * groups);
  SolveScratch s;
  for (int g = 0; g < groups; ++g)
    for (int b = 0; b < 3; ++b) {
      s.cz.setZero(static_cast<Eigen::Index>(data.constrained.size()));
      for (int k = first[g]; k < first[g + 1]; ++k) s.cz(k) = b == 2 ? 1.0 : V(data.constrained[k], b);
      s.b1.noalias() = data.step1_b * s.cz;
      s.b1 = -s.b1;
      ldlt_solve_in_place(*data.step1, s.b1, s.f1);
      data.step1_response.col(3 * g + b) = s.b1;
    }
  data.group_first = first;
}

void arap_solve_affine(const ArapData& data, const HandleTransforms& transforms, const Points2& targets, Points2& U) {
  check_targets(data, targets);
  if (data.group_first.empty()) {
    arap_solve(data, targets, U);
    return;
  }
  if (transforms.rows() != 2 * static_cast<Eigen::Index>(data.group_first.size() - 1))
    throw std::invalid_argument("ARAP: need " + std::to_string(data.group_first.size() - 1) + " group maps, got " +
                                std::to_string(transforms.rows() / 2));
  if (!transforms.allFinite()) throw std::invalid_argument("ARAP: a group map is not finite");
  SolveScratch& s = scratch();
  pack_targets(targets, s);
  step1_affine(data, transforms, targets, U);
  scale_adjust(data, s, U);
  if (data.settings.fold_free) repair_folds(data, U);
}

}  // namespace livecanvas
