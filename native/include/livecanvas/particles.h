#pragma once
// Particles: the points strokes are anchored on (thesis §3.1 items 9–11, §2.2). A particle is
// born once on the rest mesh as (triangle, barycentric coordinates) plus its own random
// attributes, and every frame it is carried to the barycentric image of its point in the
// deformed triangle — so strokes ride the drawing and never swim (no shower-door effect).
//
// Generators:
//   uniform_particles      Algorithm 3: a triangle with probability ∝ its area, a point in it by
//                          eq. 3.1–3.2;
//   blue_noise_particles   uniform candidates thinned by weighted sample elimination (Yuksel
//                          2015): no two particles close together, exact count;
//   select_by_tone         keeps each particle with a probability that makes dot coverage
//                          follow a tone, accounting for overlap (Secord et al. 2002);
//   locate_particles       particles at given points of a 2D layout of the mesh (e.g. weighted
//                          Voronoi stipples placed in a reference's UV space).
#include "livecanvas/handles.h"

#include <Eigen/Core>
#include <cstdint>

namespace livecanvas {

// Random attributes, uniform in [0, 1), one column each; what a style makes of them (a size
// jitter, an angle jitter, a colour jitter, a draw order) is the style's business. Column
// `keep` decides tone selection, independently of the others.
enum ParticleAttribute { kSize = 0, kAngle = 1, kColor = 2, kOrder = 3, kKeep = 4, kAttributeCount = 5 };

struct Particles {
  Eigen::VectorXi triangle;                                            // #P
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> barycentric;  // #P by 3, rows sum to 1
  Eigen::Matrix<float, Eigen::Dynamic, kAttributeCount, Eigen::RowMajor> random;  // #P by 5
  Eigen::Index size() const { return triangle.size(); }
};

// Inputs:
//   V      #V by 2 rest vertex positions
//   F      #F by 3 triangles (zero-area ones never receive particles)
//   count  number of particles (0 … 50,000,000)
//   seed   the same seed gives the same particles, bit for bit, on every platform
// Throws std::invalid_argument for non-finite vertices, bad indices, a mesh without area or a
// count out of range.
Particles uniform_particles(const Points2& V, const Triangles3& F, std::int64_t count, std::uint64_t seed);

// As uniform_particles, but spread evenly: 4 × count uniform candidates, then the candidate
// with the most close neighbours is removed until count remain (Yuksel 2015's weighted sample
// elimination, r_max from the mesh area). Survivors keep their candidates' random attributes.
Particles blue_noise_particles(const Points2& V, const Triangles3& F, std::int64_t count, std::uint64_t seed);

// Inputs:
//   particles  any particles
//   darkness   #P tone at each particle, 0 (paper) … 1 (full ink); clamped to [0, 1]
//   coverage   the fraction of paper the dots cover where darkness is 1, in (0, 1)
// Returns the particles kept. Dots dropped at random cover 1 − exp(−n a) of the paper (n dots
// of area a per unit area), not n a: keeping a particle with probability
// ln(1 − coverage · darkness) / ln(1 − coverage) makes the covered fraction track
// coverage · darkness instead of saturating in dark areas. A particle's fate depends only on
// its own `keep` attribute and its tone, so it flickers in and out only when its tone moves.
Particles select_by_tone(const Particles& particles, const Eigen::VectorXf& darkness, double coverage);

// Points of a 2D layout of the mesh found on it, in point order: point(k) lies in
// triangle(k) at barycentric(k) (points outside every triangle are left out).
struct LocatedPoints {
  Eigen::VectorXi point;                                                 // #K
  Eigen::VectorXi triangle;                                              // #K
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> barycentric;  // #K by 3
};

// Inputs:
//   layout   #V by 2 positions of the mesh's vertices in some 2D layout (UVs, rest pose)
//   F        #F by 3 triangles
//   points   #P by 2 points in that layout
//   threads  0 = all cores; the same result on any count
// Returns where each point inside a triangle lies (a point on an edge shared by two triangles
// belongs to the one listed first). locate_particles is this with random attributes, sorted;
// a lookup (a plan's picture of the reference) needs neither.
LocatedPoints locate_points(const Points2& layout, const Triangles3& F, const Points2& points, int threads = 0);

// Inputs:
//   layout  #V by 2 positions of the mesh's vertices in some 2D layout (UVs, rest pose)
//   F       #F by 3 triangles
//   points  #P by 2 points in that layout
//   seed    for the random attributes of the particles made
// Output (optional):
//   source  #P index of the point each particle was made from
// Returns a particle for every point inside a triangle of the layout (points outside every
// triangle are dropped), sorted by triangle.
Particles locate_particles(const Points2& layout, const Triangles3& F, const Points2& points, std::uint64_t seed,
                           Eigen::VectorXi* source = nullptr);

// Inputs:
//   V          #V by 2 vertex positions of the (deformed) mesh
//   F          #F by 3 triangles, as when the particles were made
//   particles  #P particles
// Output:
//   positions  #P by 2 barycentric images of the particles in V
// Throws std::invalid_argument when a particle names a triangle that F does not have.
void map_particles(const Points2& V, const Triangles3& F, const Particles& particles, Points2& positions);

// map_particles of every particle in order, read where they lie (a caller's arrays, no copy):
//   triangle     #P triangle of each particle
//   barycentric  #P by 3 barycentric coordinates
// Output:
//   positions    #P by 2
// Throws std::invalid_argument for a triangle out of range or mismatched lengths.
void map_particle_arrays(const Points2& V, const Triangles3& F, const Eigen::Ref<const Eigen::VectorXi>& triangle,
                         const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& barycentric,
                         Points2& positions);

// map_particles for some of the particles, read where they lie (a caller's arrays, no copy):
//   triangle     #P triangle of each particle
//   barycentric  #P by 3 barycentric coordinates
//   indices      #K indices into the particles, in the order wanted (a draw order, say)
// Output:
//   positions    #K by 2
// Throws std::invalid_argument for an index or a triangle out of range.
void map_particle_subset(const Points2& V, const Triangles3& F, const Eigen::Ref<const Eigen::VectorXi>& triangle,
                         const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>>& barycentric,
                         const Eigen::Ref<const Eigen::VectorXi>& indices, Points2& positions);

// The linear part of each triangle's affine map rest → deformed, as #F by 4 rows
// (a00, a01, a10, a11): a particle's stroke turns and scales with it. Zero-area rest
// triangles get the identity.
Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> triangle_jacobians(const Points2& rest, const Points2& deformed,
                                                                             const Triangles3& F);

}  // namespace livecanvas
