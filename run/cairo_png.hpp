// The Cairo pieces that the 2D and the 3D pictures share (render_png.hpp, render_png_3d.hpp):
// owning handles, colours, a stroked segment, and the PNG written to path.tmp then renamed.
#pragma once

#include <cairo.h>

#include <memory>
#include <string>

#include "render_png.hpp"
#include "vec2.hpp"

namespace compacta::cairo_png {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using Context = std::unique_ptr<cairo_t, ContextDeleter>;

inline void set_colour(cairo_t* cr, Rgb c) {
  cairo_set_source_rgb(cr, c.r, c.g, c.b);
}

// a + t (b − a), t in [0, 1].
inline Rgb mix(Rgb a, Rgb b, double t) {
  return {a.r + t * (b.r - a.r), a.g + t * (b.g - a.g), a.b + t * (b.b - a.b)};
}

inline void line(cairo_t* cr, Vec2 a, Vec2 b) {
  cairo_move_to(cr, a.x, a.y);
  cairo_line_to(cr, b.x, b.y);
  cairo_stroke(cr);
}

// Throws std::runtime_error if Cairo failed while drawing on cr, or if the file cannot be
// written; the picture appears at `path` complete or not at all.
void write_png(cairo_t* cr, cairo_surface_t* surface, const std::string& path);

}  // namespace compacta::cairo_png
