#include "render_png_3d.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "cairo_png.hpp"
#include "output_vtk_3d.hpp"

namespace compacta {

namespace {

using cairo_png::line;
using cairo_png::mix;
using cairo_png::set_colour;

Vec2 xy(Vec3 p) {
  return {p.x, p.y};
}

double mean_sphere_radius(const World3& world) {
  const auto& spheres = world.bodies().spheres;
  if (spheres.empty()) return 1.0;
  double sum = 0.0;
  for (const std::uint32_t b : spheres) sum += world.radius(BodyId{b});
  return sum / static_cast<double>(spheres.size());
}

// The slab |z − z0| < w of the picture; offset(z) is z − z0, with a periodic z boundary taken
// to the nearest image (in [−L_z/2, L_z/2]).
struct Slice {
  double z0 = 0.0, w = 1.0;  // [length]
  double period_z = 0.0;     // L_z, 0 if not periodic
  double offset(double z) const {
    const double d = z - z0;
    return period_z > 0.0 ? d - period_z * std::round(d / period_z) : d;
  }
};

Slice slice_of(const World3& world, const RenderSettings3& s) {
  Slice sl;
  const Periodicity3& box = world.box();
  sl.period_z = box.z ? box.period_z : 0.0;
  sl.w = s.slice_half_width > 0.0 ? s.slice_half_width : mean_sphere_radius(world);
  if (!s.centre_slice) {
    sl.z0 = s.slice_z;
  } else if (box.z) {
    sl.z0 = 0.5 * box.period_z;
  } else {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const std::uint32_t b : world.bodies().spheres) {
      lo = std::min(lo, world.bodies().pose[b].x.z);
      hi = std::max(hi, world.bodies().pose[b].x.z);
    }
    sl.z0 = lo <= hi ? 0.5 * (lo + hi) : 0.0;
  }
  return sl;
}

// x offsets at which an object spanning [lo, hi] in x is drawn (itself and, with a periodic x
// boundary, its image across each seam it crosses; the box clip cuts the rest), as in 2D.
std::vector<double> images(double lo, double hi, const World3& world, const RenderSettings& s) {
  std::vector<double> shifts{0.0};
  const Periodicity3& box = world.box();
  if (!box.x || !s.draw_periodic_images) return shifts;
  if (lo < 0.0) shifts.push_back(box.period_x);
  if (hi > box.period_x) shifts.push_back(-box.period_x);
  return shifts;
}

// Sections of the slab's spheres by the plane z = z0, filled by depth.
void draw_spheres(cairo_t* cr, const World3& world, const Slice& sl, const RenderSettings3& s,
                  double px) {
  cairo_set_line_width(cr, s.picture.outline_px * px);
  for (const std::uint32_t index : world.bodies().spheres) {
    const BodyId b{index};
    const Vec3 x = world.position(b);
    const double r = world.radius(b);
    const double dz = sl.offset(x.z);
    if (std::abs(dz) >= sl.w || std::abs(dz) >= r) continue;
    const double section = std::sqrt(r * r - dz * dz);  // radius of the cut [length]
    const Rgb fill = mix(s.far_fill, s.near_fill, 0.5 * (dz / sl.w + 1.0));
    for (const double shift : images(x.x - section, x.x + section, world, s.picture)) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, x.x + shift, x.y, section, 0.0, 2.0 * std::numbers::pi);
      set_colour(cr, fill);
      cairo_fill_preserve(cr);
      set_colour(cr, s.picture.disk_outline);
      cairo_stroke(cr);
    }
  }
}

// The contacts whose contact point (mid-gap: x_a + (r_a + h/2) n for a pair) lies in the slab:
// necks as thin lines, then the forces, width |R_n| × scale, as draw_network in 2D.
void draw_network(cairo_t* cr, const World3& world, const Slice& sl, const RenderSettings3& s3,
                  double px) {
  const RenderSettings& s = s3.picture;
  std::vector<ContactLine3> lines;
  for (const ContactLine3& l : contact_lines(world)) {
    if (l.kind != ContactKind::disk_disk && !s.draw_wall_forces) continue;
    const ContactView3& c = l.contact;
    const double z = l.kind == ContactKind::disk_disk
                         ? l.from.z + (world.radius(c.a) + 0.5 * c.gap) * c.normal.z
                         : l.to.z;
    if (std::abs(sl.offset(z)) < sl.w) lines.push_back(l);
  }
  auto draw = [&](const ContactLine3& l) {
    const Vec2 a = xy(l.from), b = xy(l.to);
    for (const double shift : images(std::min(a.x, b.x), std::max(a.x, b.x), world, s)) {
      line(cr, a + Vec2{shift, 0.0}, b + Vec2{shift, 0.0});
    }
  };
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  if (s.draw_necks) {
    set_colour(cr, s.neck);
    cairo_set_line_width(cr, s.neck_px * px);
    for (const ContactLine3& l : lines) {
      if (l.contact.neck) draw(l);
    }
  }
  if (!s.draw_forces) return;
  double scale = s.force_line_scale;  // [length/force]
  if (scale <= 0.0) {
    double f_max = 0.0;
    for (const ContactLine3& l : lines) f_max = std::max(f_max, std::abs(l.contact.force_n));
    scale = f_max > 0.0 ? 0.6 * mean_sphere_radius(world) / f_max : 0.0;
  }
  for (const ContactLine3& l : lines) {
    const double f = l.contact.force_n;
    if (f == 0.0 || scale <= 0.0) continue;
    set_colour(cr, f > 0.0 ? s.compressive : s.tensile);
    cairo_set_line_width(cr, std::abs(f) * scale);
    draw(l);
  }
}

// Horizontal planes (the floor) and the piston (1.5 times wider) as lines across the view, the
// periodic box in x as a dashed rectangle.
void draw_walls_and_box(cairo_t* cr, const World3& world, const RenderView& v,
                        const RenderSettings& s, double px) {
  const Bodies3& bodies = world.bodies();
  const double reach = (v.x_max - v.x_min) + 2.0 * v.margin_px * px;
  set_colour(cr, s.wall);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  for (std::uint32_t b = 0; s.draw_walls && b < bodies.size(); ++b) {
    const BodyInfo3& info = bodies.info[b];
    if (info.kind == BodyKind::disk || info.normal.x != 0.0 || info.normal.z != 0.0) continue;
    const double y = bodies.pose[b].x.y;
    cairo_set_line_width(cr, (info.kind == BodyKind::piston ? 1.5 : 1.0) * s.wall_px * px);
    line(cr, {v.x_min - reach, y}, {v.x_max + reach, y});
  }
  if (!s.draw_box || !world.box().x) return;
  const double dash = 6.0 * px;
  set_colour(cr, s.box);
  cairo_set_line_width(cr, px);
  cairo_set_dash(cr, &dash, 1, 0.0);
  cairo_rectangle(cr, 0.0, v.y_min, world.box().period_x, v.y_max - v.y_min);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

}  // namespace

RenderView render_view(const World3& world, const RenderSettings3& s) {
  const Bodies3& bodies = world.bodies();
  constexpr double inf = std::numeric_limits<double>::infinity();
  double x_lo = inf, x_hi = -inf, y_lo = inf, y_hi = -inf;
  for (const std::uint32_t index : bodies.spheres) {
    const Vec3 x = bodies.pose[index].x;
    const double r = bodies.mass[index].radius;
    x_lo = std::min(x_lo, x.x - r);
    x_hi = std::max(x_hi, x.x + r);
    y_lo = std::min(y_lo, x.y - r);
    y_hi = std::max(y_hi, x.y + r);
  }
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const BodyInfo3& info = bodies.info[b];
    if (info.kind == BodyKind::disk || info.normal.x != 0.0 || info.normal.z != 0.0) continue;
    y_lo = std::min(y_lo, bodies.pose[b].x.y);
    y_hi = std::max(y_hi, bodies.pose[b].x.y);
  }
  if (world.box().x) {
    x_lo = 0.0;
    x_hi = world.box().period_x;
  }
  return fit_render_view(x_lo, x_hi, y_lo, y_hi, s.picture);
}

void render_png(const World3& world, const std::string& path, const RenderSettings3& s) {
  const RenderView v = render_view(world, s);
  const Slice sl = slice_of(world, s);
  const cairo_png::Surface surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, v.width_px, v.height_px));
  const cairo_png::Context context(cairo_create(surface.get()));
  cairo_t* cr = context.get();
  set_colour(cr, s.picture.background);
  cairo_paint(cr);

  // World coordinates (x, y) from here on, y up; `px` is one pixel in lengths.
  cairo_translate(cr, v.margin_px, v.height_px - v.margin_px);
  cairo_scale(cr, v.scale, -v.scale);
  cairo_translate(cr, -v.x_min, -v.y_min);
  const double px = 1.0 / v.scale;

  cairo_save(cr);
  if (world.box().x) {
    const double tall = (v.height_px + v.margin_px) * px;
    cairo_rectangle(cr, 0.0, v.y_min - tall, world.box().period_x, 3.0 * tall);
    cairo_clip(cr);
  }
  draw_spheres(cr, world, sl, s, px);
  if (s.picture.draw_forces || s.picture.draw_necks) draw_network(cr, world, sl, s, px);
  cairo_restore(cr);
  draw_walls_and_box(cr, world, v, s.picture, px);
  cairo_png::write_png(cr, surface.get(), path);
}

}  // namespace compacta
