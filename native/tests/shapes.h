#pragma once
// Test regions with areas known in closed form.
#include "livecanvas/region.h"
#include <cmath>

namespace livecanvas::test {

inline Loop circle(double cx, double cy, double r, int n, bool clockwise = false) {
  Loop loop(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = (clockwise ? -1.0 : 1.0) * 2.0 * M_PI * i / n;
    loop.row(i) << cx + r * std::cos(t), cy + r * std::sin(t);
  }
  return loop;
}

inline Loop rectangle(double x0, double y0, double x1, double y1) {
  Loop loop(4, 2);
  loop << x0, y0, x1, y0, x1, y1, x0, y1;
  return loop;
}

// Sum of the loops' signed areas: the area of a region whose outer loops run counter-clockwise
// and holes clockwise (as region_boolean and filled_region return them).
inline double area_of(const Region& r) {
  double a = 0.0;
  for (const Loop& l : r) a += signed_area(l);
  return a;
}

// Area of a regular n-gon inscribed in a circle of radius r.
inline double polygon_area(double r, int n) { return 0.5 * n * r * r * std::sin(2.0 * M_PI / n); }

}  // namespace livecanvas::test
