#include "render_png.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cairo_png.hpp"
#include "output_vtk.hpp"

namespace compacta {

namespace {

constexpr int kCairoMaxPx = 32767;

using cairo_png::line;
using cairo_png::mix;
using cairo_png::set_colour;

// The x offsets at which an object spanning [lo, hi] in x is drawn: itself, and with a periodic
// boundary the image on the other side of each seam it crosses (the box clip cuts the rest).
std::vector<double> images(double lo, double hi, const World& world, const RenderSettings& s) {
  std::vector<double> shifts{0.0};
  const WorldSettings& ws = world.settings();
  if (!ws.periodic_x || !s.draw_periodic_images) return shifts;
  if (lo < 0.0) shifts.push_back(ws.period_x);
  if (hi > ws.period_x) shifts.push_back(-ws.period_x);
  return shifts;
}

double mean_disk_radius(const World& world) {
  const auto& disks = world.bodies().disks;
  if (disks.empty()) return 1.0;
  double sum = 0.0;
  for (const std::uint32_t b : disks) sum += world.radius(BodyId{b});
  return sum / static_cast<double>(disks.size());
}

// Line width per unit |R_n| [length/force]: the setting, or the largest drawn |R_n| → 0.6 r̄.
double force_scale(const std::vector<ContactLine>& lines, const World& world,
                   const RenderSettings& s) {
  if (s.force_line_scale > 0.0) return s.force_line_scale;
  double f_max = 0.0;
  for (const ContactLine& l : lines) f_max = std::max(f_max, std::abs(l.contact.force_n));
  return f_max > 0.0 ? 0.6 * mean_disk_radius(world) / f_max : 0.0;
}

void draw_disks(cairo_t* cr, const World& world, const RenderSettings& s, double px) {
  const auto& disks = world.bodies().disks;
  double v_max = 0.0;
  for (const std::uint32_t b : disks) v_max = std::max(v_max, length(world.velocity(BodyId{b})));
  cairo_set_line_width(cr, s.outline_px * px);
  for (const std::uint32_t index : disks) {
    const BodyId b{index};
    const Vec2 x = world.position(b);
    const double r = world.radius(b);
    const Rgb fill = s.colour_by_speed && v_max > 0.0
                         ? mix(s.disk_fill, s.fast, length(world.velocity(b)) / v_max)
                         : s.disk_fill;
    for (const double shift : images(x.x - r, x.x + r, world, s)) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, x.x + shift, x.y, r, 0.0, 2.0 * std::numbers::pi);
      set_colour(cr, fill);
      cairo_fill_preserve(cr);
      set_colour(cr, s.disk_outline);
      cairo_stroke(cr);
    }
  }
}

// Necks first as thin lines, then the forces on top: a neck without force stays visible as a
// thin line, a loaded one is covered by its force line.
void draw_network(cairo_t* cr, const World& world, const RenderSettings& s, double px) {
  const std::vector<ContactLine> lines = contact_lines(world);
  auto shown = [&](const ContactLine& l) {
    return l.kind == ContactKind::disk_disk || s.draw_wall_forces;
  };
  auto draw = [&](const ContactLine& l) {
    for (const double shift :
         images(std::min(l.from.x, l.to.x), std::max(l.from.x, l.to.x), world, s)) {
      line(cr, l.from + Vec2{shift, 0.0}, l.to + Vec2{shift, 0.0});
    }
  };
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  if (s.draw_necks) {
    set_colour(cr, s.neck);
    cairo_set_line_width(cr, s.neck_px * px);
    for (const ContactLine& l : lines) {
      if (l.contact.neck && shown(l)) draw(l);
    }
  }
  if (!s.draw_forces) return;
  const double scale = force_scale(lines, world, s);
  for (const ContactLine& l : lines) {
    const double f = l.contact.force_n;
    if (!shown(l) || f == 0.0 || scale <= 0.0) continue;
    set_colour(cr, f > 0.0 ? s.compressive : s.tensile);
    cairo_set_line_width(cr, std::abs(f) * scale);
    draw(l);
  }
}

// Walls as lines across the whole view (horizontal ones exactly, inclined ones clipped), the
// piston 1.5 times wider.
void draw_walls(cairo_t* cr, const World& world, const RenderView& v, const RenderSettings& s,
                double px) {
  const Bodies& bodies = world.bodies();
  const double reach = 2.0 * (v.x_max - v.x_min + v.y_max - v.y_min) + 2.0 * v.margin_px * px;
  const Vec2 centre{0.5 * (v.x_min + v.x_max), 0.5 * (v.y_min + v.y_max)};
  set_colour(cr, s.wall);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const BodyInfo& info = bodies.info[b];
    if (info.kind == BodyKind::disk) continue;
    const Vec2 p = bodies.pose[b].x;
    const Vec2 t = perp(info.normal);
    const Vec2 foot = p + dot(centre - p, t) * t;  // point of the line nearest the view centre
    cairo_set_line_width(cr, (info.kind == BodyKind::piston ? 1.5 : 1.0) * s.wall_px * px);
    line(cr, foot - reach * t, foot + reach * t);
  }
}

// The periodic box: dashed seams at x = 0 and L_x between the lowest and highest wall (or the
// view's bounds), and the bottom and top edges.
void draw_box(cairo_t* cr, const World& world, const RenderView& v, const RenderSettings& s,
              double px) {
  const WorldSettings& ws = world.settings();
  if (!ws.periodic_x) return;
  const double dash = 6.0 * px;
  set_colour(cr, s.box);
  cairo_set_line_width(cr, px);
  cairo_set_dash(cr, &dash, 1, 0.0);
  cairo_rectangle(cr, 0.0, v.y_min, ws.period_x, v.y_max - v.y_min);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

}  // namespace

Vec2 RenderView::to_pixel(Vec2 p) const {
  return {margin_px + (p.x - x_min) * scale,
          static_cast<double>(height_px) - margin_px - (p.y - y_min) * scale};
}

RenderView fit_render_view(double x_lo, double x_hi, double y_lo, double y_hi,
                           const RenderSettings& s) {
  RenderView v;
  v.x_min = x_lo < x_hi ? x_lo : 0.0;
  v.x_max = x_lo < x_hi ? x_hi : 1.0;
  if (!(y_lo < y_hi)) {  // nothing, or a single height: a square view around it
    const double c = std::isfinite(y_lo) ? y_lo : 0.5 * (v.x_max - v.x_min);
    y_lo = c - 0.5 * (v.x_max - v.x_min);
    y_hi = c + 0.5 * (v.x_max - v.x_min);
  }
  v.y_min = y_lo;
  v.y_max = y_hi;
  v.margin_px = s.margin_px;
  v.width_px = s.width_px;
  const double inner = s.width_px - 2.0 * s.margin_px;
  if (s.width_px > kCairoMaxPx || inner <= 0.0) {
    throw std::invalid_argument("render width must exceed twice the margin and be <= 32767 px");
  }
  v.scale = inner / (v.x_max - v.x_min);
  // No sliver row for a view taller than a whole number of pixels by round-off only.
  const double height = std::ceil((v.y_max - v.y_min) * v.scale + 2.0 * s.margin_px - 1e-6);
  if (height > kCairoMaxPx) throw std::invalid_argument("rendered picture taller than 32767 px");
  v.height_px = static_cast<int>(height);
  return v;
}

RenderView render_view(const World& world, const RenderSettings& s) {
  const Bodies& bodies = world.bodies();
  const WorldSettings& ws = world.settings();
  constexpr double inf = std::numeric_limits<double>::infinity();
  double x_lo = inf, x_hi = -inf, y_lo = inf, y_hi = -inf;
  for (const std::uint32_t index : bodies.disks) {
    const Vec2 x = bodies.pose[index].x;
    const double r = bodies.mass[index].radius;
    x_lo = std::min(x_lo, x.x - r);
    x_hi = std::max(x_hi, x.x + r);
    y_lo = std::min(y_lo, x.y - r);
    y_hi = std::max(y_hi, x.y + r);
  }
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const BodyInfo& info = bodies.info[b];
    if (info.kind == BodyKind::disk || info.normal.x != 0.0) continue;  // horizontal walls only
    y_lo = std::min(y_lo, bodies.pose[b].x.y);
    y_hi = std::max(y_hi, bodies.pose[b].x.y);
  }
  if (ws.periodic_x) {
    x_lo = 0.0;
    x_hi = ws.period_x;
  }
  return fit_render_view(x_lo, x_hi, y_lo, y_hi, s);
}

void render_png(const World& world, const std::string& path, const RenderSettings& s) {
  const RenderView v = render_view(world, s);
  const cairo_png::Surface surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, v.width_px, v.height_px));
  const cairo_png::Context context(cairo_create(surface.get()));
  cairo_t* cr = context.get();
  set_colour(cr, s.background);
  cairo_paint(cr);

  // World coordinates from here on, y up; `px` is one pixel in lengths.
  cairo_translate(cr, v.margin_px, v.height_px - v.margin_px);
  cairo_scale(cr, v.scale, -v.scale);
  cairo_translate(cr, -v.x_min, -v.y_min);
  const double px = 1.0 / v.scale;

  cairo_save(cr);
  if (world.settings().periodic_x) {
    // Everything inside the box; the images fill in what crosses a seam.
    const double tall = (v.height_px + v.margin_px) * px;
    cairo_rectangle(cr, 0.0, v.y_min - tall, world.settings().period_x, 3.0 * tall);
    cairo_clip(cr);
  }
  draw_disks(cr, world, s, px);
  if (s.draw_forces || s.draw_necks) draw_network(cr, world, s, px);
  cairo_restore(cr);
  if (s.draw_walls) draw_walls(cr, world, v, s, px);
  if (s.draw_box) draw_box(cr, world, v, s, px);

  cairo_png::write_png(cr, surface.get(), path);
}

}  // namespace compacta
