#include "livecanvas/carried_stamps.h"

#include "check_mesh.h"

#include <stdexcept>
#include <string>

// The axes as numpy rounded them (the add-on made them in numpy before, and a frame's bits stay
// those), the centres as particles.cpp rounds them.
#include "no_fused_multiply_add.h"

namespace livecanvas {

namespace {

void check_inputs(const Points2& V, const Triangles3& F, const StampAxes& J, const Eigen::Ref<const Eigen::VectorXi>& triangle,
                  const Eigen::Ref<const Barycentric>& barycentric, const Eigen::Ref<const StampAxes>& rest) {
  const Eigen::Index k = triangle.size();
  if (barycentric.rows() != k || rest.rows() != k)
    throw std::invalid_argument("carried stamps: " + std::to_string(k) + " triangles but " + std::to_string(barycentric.rows()) +
                                " barycentric rows and " + std::to_string(rest.rows()) + " rest rectangles");
  if (J.rows() != F.rows())
    throw std::invalid_argument("carried stamps: " + std::to_string(J.rows()) + " triangle maps for " + std::to_string(F.rows()) +
                                " triangles");
  mesh_detail::check_mesh(V, F, "carried stamps");
}

}  // namespace

void carried_stamps(const Points2& V, const Triangles3& F, const StampAxes& J, const Eigen::Ref<const Eigen::VectorXi>& triangle,
                    const Eigen::Ref<const Barycentric>& barycentric, const Eigen::Ref<const StampAxes>& rest, Points2& centers,
                    StampAxes& axes) {
  check_inputs(V, F, J, triangle, barycentric, rest);
  const Eigen::Index k = triangle.size();
  // Into arrays of our own, handed over only when every stamp's triangle was good: each index
  // is checked as it is read, once (the arrays may be a caller's numpy buffers, read with the
  // GIL released, where a value checked in one pass could have changed by the next).
  Points2 c_out(k, 2);
  StampAxes a_out(k, 4);
  const double* v = V.data();
  const int* f = F.data();
  const double* j = J.data();
  for (Eigen::Index s = 0; s < k; ++s) {
    const int t = triangle(s);
    if (t < 0 || t >= F.rows())
      throw std::invalid_argument("carried stamps: stamp " + std::to_string(s) + " names triangle " + std::to_string(t) +
                                  " of a mesh with " + std::to_string(F.rows()));
    const int* c = f + 3 * t;
    const double *a = v + 2 * c[0], *b = v + 2 * c[1], *d = v + 2 * c[2];
    const double w0 = barycentric(s, 0), w1 = barycentric(s, 1), w2 = barycentric(s, 2);
    // The sums in map_particles' order, so a stamp sits exactly where its particle maps.
    c_out(s, 0) = w0 * a[0] + w1 * b[0] + w2 * d[0];
    c_out(s, 1) = w0 * a[1] + w1 * b[1] + w2 * d[1];
    const double* m = j + 4 * t;
    const double cl = rest(s, 0), sl = rest(s, 1), cw = rest(s, 2), sw = rest(s, 3);
    a_out(s, 0) = m[0] * cl + m[1] * sl;
    a_out(s, 1) = m[2] * cl + m[3] * sl;
    a_out(s, 2) = m[1] * cw - m[0] * sw;
    a_out(s, 3) = m[3] * cw - m[2] * sw;
  }
  centers.swap(c_out);
  axes.swap(a_out);
}

}  // namespace livecanvas
