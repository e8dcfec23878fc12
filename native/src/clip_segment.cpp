#include "clip_segment.h"

#include <algorithm>
#include <cmath>

namespace livecanvas {
namespace draw_detail {

bool clip_segment(double& px, double& py, double& qx, double& qy, double x0, double y0, double x1, double y1,
                  double& s0, double& s1) {
  s0 = 0.0, s1 = 2.0;
  const auto inside = [&](double x, double y) { return x >= x0 && x <= x1 && y >= y0 && y <= y1; };
  if (inside(px, py) && inside(qx, qy)) return true;
  const double hx = 0.5 * qx - 0.5 * px, hy = 0.5 * qy - 0.5 * py;
  int k0 = -1, k1 = -1;  // the sides that cut each end
  const double dir[4] = {-hx, hx, -hy, hy};
  const double room[4] = {px - x0, x1 - px, py - y0, y1 - py};
  for (int k = 0; k < 4; ++k) {
    if (dir[k] == 0.0) {
      if (room[k] < 0.0) return false;
      continue;
    }
    const double s = room[k] / dir[k];
    // A tie with the starting bounds still cuts an end that lies outside: for a segment from
    // 1e158 to −3e76 the far end's parameter rounds to exactly 2.
    if (dir[k] < 0.0 && (s > s0 || (s == s0 && k0 < 0 && !inside(px, py)))) s0 = s, k0 = k;
    if (dir[k] > 0.0 && (s < s1 || (s == s1 && k1 < 0 && !inside(qx, qy)))) s1 = s, k1 = k;
  }
  if (!(s0 <= s1)) return false;
  const double side[4] = {x0, x1, y0, y1};
  const auto put_on_side = [&](int k, double bx, double by, double& x, double& y) {
    if (k < 2) {
      x = side[k];
      y = by + (x - bx) * (hy / hx);
    } else {
      y = side[k];
      x = bx + (y - by) * (hx / hy);
    }
    x = std::clamp(x, x0, x1);
    y = std::clamp(y, y0, y1);
  };
  const double sx = px, sy = py, ex = qx, ey = qy;
  if (k0 >= 0) put_on_side(k0, sx, sy, px, py);
  if (k1 >= 0) put_on_side(k1, ex, ey, qx, qy);
  // An end no side cut lies inside, up to rounding: the box is a promise to the callers, who
  // turn these into integers.
  px = std::clamp(px, x0, x1), py = std::clamp(py, y0, y1);
  qx = std::clamp(qx, x0, x1), qy = std::clamp(qy, y0, y1);
  return std::isfinite(px) && std::isfinite(py) && std::isfinite(qx) && std::isfinite(qy);
}

}  // namespace draw_detail
}  // namespace livecanvas
