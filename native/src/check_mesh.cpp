#include "check_mesh.h"

#include <stdexcept>
#include <string>

namespace livecanvas {
namespace mesh_detail {

void check_triangles(Eigen::Index vertex_count, const Triangles3& F, const char* what) {
  for (Eigen::Index i = 0; i < F.size(); ++i) {
    const int v = F.data()[i];
    if (v < 0 || v >= vertex_count)
      throw std::invalid_argument(std::string(what) + ": triangle " + std::to_string(i / 3) + " names vertex " + std::to_string(v) +
                                  " of " + std::to_string(vertex_count));
  }
}

void check_vertices(const Points2& V, const char* what, const char* noun) {
  if (!V.allFinite())  // the row named only on the way out
    for (Eigen::Index r = 0; r < V.rows(); ++r)
      if (!V.row(r).allFinite())
        throw std::invalid_argument(std::string(what) + ": " + noun + " " + std::to_string(r) + " is not finite");
}

void check_mesh(const Points2& V, const Triangles3& F, const char* what) {
  check_vertices(V, what);
  check_triangles(V.rows(), F, what);
}

}  // namespace mesh_detail
}  // namespace livecanvas
