#include "livecanvas/composite_faces.h"

#include "check_mesh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace livecanvas {
namespace {

constexpr double kSub = 256.0;  // fixed-point steps per pixel
// Snapped coordinates stay below 2^24 steps, so edge-function products (< 2^50) are exact
// in double precision. Geometry beyond the guard band is clipped away first.
constexpr double kGuard = 60000.0;

using P2 = Eigen::Vector2d;

// Intersection of segment (a, b) with x = c (axis 0) or y = c (axis 1), computed from the
// endpoints in a canonical order so that two triangles sharing the edge get the same point.
P2 cut(P2 a, P2 b, int axis, double c) {
  if (b(0) < a(0) || (b(0) == a(0) && b(1) < a(1))) std::swap(a, b);
  const double t = (c - a(axis)) / (b(axis) - a(axis));
  P2 p = a + t * (b - a);
  p(axis) = c;
  return p;
}

std::vector<P2> clip(std::vector<P2> poly, double lo_x, double hi_x, double lo_y, double hi_y) {
  const double bound[4] = {lo_x, hi_x, lo_y, hi_y};
  for (int side = 0; side < 4 && !poly.empty(); ++side) {
    const int axis = side / 2;
    const bool keep_above = side % 2 == 0;
    auto in = [&](const P2& p) { return keep_above ? p(axis) >= bound[side] : p(axis) <= bound[side]; };
    std::vector<P2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const P2& a = poly[i];
      const P2& b = poly[(i + 1) % poly.size()];
      if (in(a)) out.push_back(a);
      if (in(a) != in(b)) out.push_back(cut(a, b, axis, bound[side]));
    }
    poly.swap(out);
  }
  return poly;
}

struct Layer {
  int x0, y0, w, h;
  std::vector<float> rgba;
};

// Adds the triangle's sample coverage, times its colour, into the layer.
void cover(P2 a, P2 b, P2 c, const float* color, int spa, Layer& layer) {
  auto snap = [](const P2& p) { return P2(std::nearbyint(p(0) * kSub), std::nearbyint(p(1) * kSub)); };
  a = snap(a);
  b = snap(b);
  c = snap(c);
  double area = (b(0) - a(0)) * (c(1) - a(1)) - (b(1) - a(1)) * (c(0) - a(0));
  if (area == 0.0) return;
  if (area < 0.0) {
    std::swap(b, c);
    area = -area;
  }
  const P2 v[3] = {a, b, c};
  // Edge i runs v[i] → v[i+1]; a sample exactly on it counts when the edge is top or left.
  double ex[3], ey[3], e0[3];
  bool inclusive[3];
  for (int i = 0; i < 3; ++i) {
    const P2& p = v[i];
    const P2& q = v[(i + 1) % 3];
    ex[i] = q(0) - p(0);
    ey[i] = q(1) - p(1);
    e0[i] = ex[i] * p(1) - ey[i] * p(0);  // E(s) = ex*(sy - py) - ey*(sx - px) = ex*sy - ey*sx - e0
    inclusive[i] = ey[i] < 0.0 || (ey[i] == 0.0 && ex[i] < 0.0);
  }
  const double minx = std::min({a(0), b(0), c(0)}) / kSub, maxx = std::max({a(0), b(0), c(0)}) / kSub;
  const double miny = std::min({a(1), b(1), c(1)}) / kSub, maxy = std::max({a(1), b(1), c(1)}) / kSub;
  const int px0 = std::max(layer.x0, static_cast<int>(std::floor(minx)));
  const int px1 = std::min(layer.x0 + layer.w - 1, static_cast<int>(std::floor(maxx)));
  const int py0 = std::max(layer.y0, static_cast<int>(std::floor(miny)));
  const int py1 = std::min(layer.y0 + layer.h - 1, static_cast<int>(std::floor(maxy)));
  const double step = kSub / spa;
  const float weight = 1.0f / static_cast<float>(spa * spa);
  for (int py = py0; py <= py1; ++py) {
    for (int px = px0; px <= px1; ++px) {
      int count = 0;
      for (int sy = 0; sy < spa; ++sy) {
        const double y = py * kSub + (sy + 0.5) * step;
        for (int sx = 0; sx < spa; ++sx) {
          const double x = px * kSub + (sx + 0.5) * step;
          bool in = true;
          for (int i = 0; i < 3 && in; ++i) {
            const double e = ex[i] * y - ey[i] * x - e0[i];
            in = e > 0.0 || (e == 0.0 && inclusive[i]);
          }
          count += in;
        }
      }
      if (!count) continue;
      float* dst = &layer.rgba[(static_cast<std::size_t>(py - layer.y0) * layer.w + (px - layer.x0)) * 4];
      const float f = count * weight;
      for (int k = 0; k < 4; ++k) dst[k] += f * color[k];
    }
  }
}

}  // namespace

void composite_faces(const Points2& V,
                     const Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>& F,
                     const Eigen::Matrix<float, Eigen::Dynamic, 4, Eigen::RowMajor>& colors,
                     int spa, Frame& frame) {
  if (spa != 1 && spa != 2 && spa != 4 && spa != 8) throw std::invalid_argument("samples per axis must be 1, 2, 4 or 8");
  if (frame.width <= 0 || frame.height <= 0 || !frame.rgba) throw std::invalid_argument("the frame has no pixels");
  if (frame.width > 32768 || frame.height > 32768) throw std::invalid_argument("frames larger than 32768 px per side are not supported");
  if (colors.rows() != F.rows()) throw std::invalid_argument("need one colour per triangle");
  mesh_detail::check_mesh(V, F, "composite faces");
  for (Eigen::Index i = 0; i < colors.size(); ++i)
    if (!std::isfinite(colors.data()[i])) throw std::invalid_argument("triangle " + std::to_string(i / 4) + " has a non-finite colour");
  if (F.rows() == 0) return;

  // The layer spans the mesh's bounding box within the frame.
  const Eigen::RowVector2d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff();
  Layer layer;
  // Clamped to the frame as doubles, then converted: a mesh far off the frame must not overflow.
  layer.x0 = static_cast<int>(std::clamp(std::floor(lo(0)), 0.0, double(frame.width)));
  layer.y0 = static_cast<int>(std::clamp(std::floor(lo(1)), 0.0, double(frame.height)));
  const int x1 = static_cast<int>(std::clamp(std::floor(hi(0)), -1.0, frame.width - 1.0));
  const int y1 = static_cast<int>(std::clamp(std::floor(hi(1)), -1.0, frame.height - 1.0));
  if (x1 < layer.x0 || y1 < layer.y0) return;
  layer.w = x1 - layer.x0 + 1;
  layer.h = y1 - layer.y0 + 1;
  layer.rgba.assign(static_cast<std::size_t>(layer.w) * layer.h * 4, 0.0f);

  const double gx0 = -1024.0, gy0 = -1024.0, gx1 = frame.width + 1024.0, gy1 = frame.height + 1024.0;
  static_assert(kGuard > 32768.0 + 1024.0, "guard band must hold the largest frame");
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const P2 a = V.row(F(f, 0)).transpose(), b = V.row(F(f, 1)).transpose(), c = V.row(F(f, 2)).transpose();
    const double minx = std::min({a(0), b(0), c(0)}), maxx = std::max({a(0), b(0), c(0)});
    const double miny = std::min({a(1), b(1), c(1)}), maxy = std::max({a(1), b(1), c(1)});
    if (maxx < 0.0 || maxy < 0.0 || minx > frame.width || miny > frame.height) continue;
    const float* color = &colors(f, 0);
    if (minx >= gx0 && maxx <= gx1 && miny >= gy0 && maxy <= gy1) {
      cover(a, b, c, color, spa, layer);
      continue;
    }
    const std::vector<P2> poly = clip({a, b, c}, gx0, gx1, gy0, gy1);
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) cover(poly[0], poly[k], poly[k + 1], color, spa, layer);
  }

  // "Over": frame = layer + frame · (1 − layer alpha). Folded meshes may cover a sample twice;
  // their layer alpha is normalised back to at most 1.
  for (int y = 0; y < layer.h; ++y) {
    for (int x = 0; x < layer.w; ++x) {
      float* src = &layer.rgba[(static_cast<std::size_t>(y) * layer.w + x) * 4];
      if (src[3] == 0.0f) continue;
      if (src[3] > 1.0f) {
        const float s = 1.0f / src[3];
        for (int k = 0; k < 4; ++k) src[k] *= s;
      }
      float* dst = &frame.rgba[(static_cast<std::size_t>(y + layer.y0) * frame.width + (x + layer.x0)) * 4];
      const float keep = 1.0f - src[3];
      for (int k = 0; k < 4; ++k) dst[k] = src[k] + dst[k] * keep;
    }
  }
}

}  // namespace livecanvas
