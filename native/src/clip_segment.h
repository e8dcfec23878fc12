#pragma once
// Internal, shared by draw_lines and draw_strokes: clipping a segment to a box and the integer
// arithmetic of snapped coordinates.
#include <cstdint>

namespace livecanvas {
namespace draw_detail {

// ⌊k / d⌋ for d > 0 (C++ division truncates toward zero).
inline std::int64_t floor_div(std::int64_t k, std::int64_t d) { return k >= 0 ? k / d : -((-k + d - 1) / d); }

// Liang–Barsky: clips segment p → q to the box [x0, x1] × [y0, y1]; false when nothing is
// left. The parameters use half the difference, h = (q − p)/2 (finite for any finite input),
// and the kept part is p + s·h for s in [s0, s1] ⊆ [0, 2], returned for callers that carry
// values along the segment (widths). A cut end is put on the box side that cut it, its other
// coordinate from the slope and the original end point: exact for axis-aligned segments and
// otherwise as precise as the input allows (where p + s·(q − p) would collapse a segment from
// −1e300 to +1e300 to a point). Results are clamped into the box and checked finite. A
// segment inside the box is left untouched, which keeps whole-pixel moves exact.
bool clip_segment(double& px, double& py, double& qx, double& qy, double x0, double y0, double x1, double y1,
                  double& s0, double& s1);

}  // namespace draw_detail
}  // namespace livecanvas
