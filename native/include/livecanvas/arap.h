#pragma once
// As-rigid-as-possible shape manipulation, Igarashi et al. 2005, exactly as thesis §3.3.3:
//   step 1, scale-free construction (eq. 3.9–3.17): minimise Σ |v2' − v2_desired|² over every
//     triangle and each of its vertices, with G' = A_fᵀA_f factored once;
//   step 2, scale adjustment (eq. 3.18–3.26): fit each rest triangle to its step-1 triangle
//     (F⁻¹ precomputed per triangle), scale it back to rest size, then join the fitted
//     triangles by least squares on their edge vectors with H' factored once, x and y solved
//     separately.
// Sparse Cholesky (Eigen SimplicialLDLT): memory linear in the mesh.
#include "livecanvas/handles.h"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <complex>
#include <memory>

namespace livecanvas {

// Step 1 is complex-linear: with points as complex numbers, ⊥ is multiplication by i, and
// eq. 3.10's residual is v2 − (1 − x01 − i·y01)·v0 − (x01 + i·y01)·v1. G' is then a Hermitian
// #free by #free complex matrix on the mesh's edge pattern, assembled directly (no A, no AᵀA).
using Complex = std::complex<double>;

// Igarashi's two steps fold the mesh where handles bend it hard (a joint turned far, two
// handles pushed together): some triangles come out inside out. With fold_free set, arap_solve
// keeps the two-step result wherever it is sound and repairs it where it is not: it moves the
// free vertices as little as possible (least squares on every triangle's Jacobian against the
// two-step one) subject to a barrier that grows without bound as a triangle's area ratio to
// rest falls to zero. Handles stay exactly at their targets.
//   - A result whose triangles all keep at least min_area_ratio of their rest area (every
//     rigid motion, most poses) is returned as the two steps made it, bit for bit: the barrier
//     is zero there and so is the repair's gradient. The repair also grows from zero as a
//     triangle nears min_area_ratio, so an animation does not jump when it starts.
//   - Otherwise: untangling first (the barrier softened by ε, finite for inverted triangles,
//     ε shrinking until none is inverted), then descent that never lets a triangle's area cross
//     zero (each step bounded by the roots of the quadratic det J(t) = 0 per triangle).
//   - A pose the handles make impossible to hold without folding (two handles pressed into
//     each other) ends after max_iterations with what was reached: check with
//     inverted_triangles.
struct ArapSettings {
  bool fold_free = false;
  int max_iterations = 200;      // repair iterations, each one solve with a prefactored matrix
  double min_area_ratio = 0.25;  // deformed / rest area below which the barrier pushes back (0 to 1)
};

struct ArapData {
  ArapSettings settings;
  int vertex_count = 0;
  std::vector<int> free_of;       // #V: index among free vertices, or -1 for constrained
  std::vector<int> constrained;   // #C constrained vertex indices
  std::vector<int> constrained_of;  // #V: index among constrained vertices, or -1
  Triangles3 triangles;           // non-degenerate triangles used
  int skipped_degenerate = 0;     // zero-area triangles left out of the energy
  // Step 1 (eq. 3.16–3.17): G' f = −B c, complex.
  std::shared_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<Complex>>> step1;
  Eigen::SparseMatrix<Complex> step1_b;  // #free by #C
  // Step 2a: per triangle, the relative coordinates, F⁻¹ in closed form (see arap_fit_triangle)
  // and the rest length of edge 0–1.
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> rel;  // #F by 2 (x01, y01)
  Eigen::VectorXd fit_shrink;  // #F: 1 / (1 + |a|²)
  Eigen::VectorXd rest_length;
  // Step 2b (eq. 3.26): H' f = L_fᵀ e − D c, real, x and y as two right-hand sides.
  std::shared_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> step2;
  Eigen::SparseMatrix<double> step2_d;  // D: #free by #C
  // Optional (arap_precompute_affine_response): step 1's result as a linear function of the
  // constrained groups' affine maps. Empty when not precomputed.
  std::vector<int> group_first;  // #G+1 offsets into constrained
  Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> step1_response;  // #free by 3#G
  // Fold-free repair (settings.fold_free only). Per triangle of `triangles`, the rest
  // gradients of its three barycentric coordinates (g0x, g0y, g1x, g1y, g2x, g2y), so that its
  // Jacobian is J = Σ_k u_k g_kᵀ, det J its area ratio; and its rest area.
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> rest_gradient;  // #F by 6
  Eigen::VectorXd rest_area;                                                // #F
  std::vector<int> repair_triangles;  // those with a free vertex (the others cannot change)
  // Which triangles touch each vertex (#V+1 offsets into vertex_triangles): a repair moves
  // only the neighbourhood of the folded triangles, grown ring by ring.
  std::vector<int> vertex_triangle_first;
  std::vector<int> vertex_triangles;
};

// The fit of eq. 3.21: the v0, v1 (4 values) whose triangle, completed by the rest relative
// coordinates (x, y), is nearest the step-1 triangle v = (v0, v1, v2) (6 values).
// With M = [I₄; aᵀ; bᵀ], a = (1−x, y, x, −y), b = (−y, 1−x, y, x): a ⊥ b and |a| = |b|, so
// F = MᵀM = I + aaᵀ + bbᵀ and F⁻¹ = I − (aaᵀ + bbᵀ)/(1 + |a|²). Precomputing F⁻¹ is then one
// scalar per triangle (shrink = 1/(1 + |a|²)) instead of a 4 by 6 matrix: the per-frame pass
// reads 24 bytes per triangle rather than 192, and the solve is bound by memory.
inline Eigen::Vector4d arap_fit_triangle(double x, double y, double shrink, const Eigen::Matrix<double, 6, 1>& v) {
  const Eigen::Vector4d a(1 - x, y, x, -y), b(-y, 1 - x, y, x);
  const Eigen::Vector4d u = v.head<4>() + a * v(4) + b * v(5);  // Mᵀ v
  return u - shrink * (a * a.dot(u) + b * b.dot(u));
}

// Inputs:
//   V            #V by 2 rest positions
//   F            #F by 3 triangles
//   constrained  #C vertex indices (distinct, at least 2 not coincident)
//   settings     see ArapSettings; fold_free adds per-triangle rest gradients and adjacency
// Throws std::invalid_argument when part of the mesh is not reached by any constrained vertex
// (the system would be singular), inputs are malformed, or settings are out of range.
void arap_precompute(const Points2& V, const Triangles3& F, const std::vector<int>& constrained, ArapData& data,
                     const ArapSettings& settings = {});

// Inputs:
//   targets  #C by 2 positions of the constrained vertices
// Output:
//   U        #V by 2 (with settings.fold_free, repaired where the two steps fold it)
void arap_solve(const ArapData& data, const Points2& targets, Points2& U);

// Optional, for constrained vertices that move in groups (handles), each group by an affine map
// of its rest positions: step 1 is then linear in the maps. With a target written as a complex
// number, a group's map sends rest (x, y) to (a11 + i·a21)·x + (a12 + i·a22)·y + (tx + i·ty),
// and step 1 is complex-linear, so its result is Σ over groups of three complex coefficients
// times three precomputed responses. Per frame that is a #free by 3#G product instead of two
// passes over G′'s factor: step 1 reads 48·#G bytes per vertex rather than ~40 bytes per
// factor entry (tens per vertex), and the solve is bound by memory. Precomputed only when it
// reads less than the factor would (few groups); otherwise data is left as it was and
// arap_solve_affine solves step 1 with the factor. The results agree to rounding.
// Inputs:
//   V      #V by 2 rest positions, as given to arap_precompute
//   first  #G+1 offsets: group g is data.constrained[first[g] .. first[g+1])
void arap_precompute_affine_response(const Points2& V, const std::vector<int>& first, ArapData& data);

// arap_solve for targets that are the groups' affine maps applied to their rest vertices.
// Inputs:
//   transforms  #G*2 by 3 stacked [A | t], the groups of arap_precompute_affine_response
//   targets     #C by 2, the same maps applied to the constrained vertices
// Output:
//   U           #V by 2
void arap_solve_affine(const ArapData& data, const HandleTransforms& transforms, const Points2& targets, Points2& U);

// The step-1 (rotation + uniform scale only) result, for tests and pictures.
void arap_solve_scale_free(const ArapData& data, const Points2& targets, Points2& U);

}  // namespace livecanvas
