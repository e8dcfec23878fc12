#pragma once
// Shared by the benchmarks whose peer is Cairo: the target cleared to transparent between
// iterations (untimed, as our frames are cleared untimed).
#include <cairo.h>

inline void clear_cairo_target(cairo_t* cr, cairo_surface_t* target) {
  cairo_save(cr);
  cairo_set_operator(cr, CAIRO_OPERATOR_CLEAR);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_flush(target);
}
