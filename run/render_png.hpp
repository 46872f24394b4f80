// Pictures of a World state (PNG, drawn with Cairo), in the manner of the paper's Figs. 4, 8, 12
// and 14: disks as circles, floor and piston as horizontal lines, the periodic box, and the force
// network as lines between the centres of contacting disks whose width is proportional to
// |R_n| ("Width of lines connecting particle centers indicates strength of the contact force",
// paper Fig. 12). y points up; a disk near the periodic seam is also drawn on the other side.
// Conventions: docs/formats-vtk-png.md.
#pragma once

#include <string>

#include "world.hpp"

namespace compacta {

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;  // components in [0, 1]
};

struct RenderSettings {
  int width_px = 1200;      // picture width [px]; the height follows the aspect ratio of the view
  double margin_px = 10;    // blank border around the view [px]
  bool draw_forces = true;  // the force network of the contacts (output_vtk.hpp contact_lines)
  // Width of a force line per unit |R_n| [length/force]; 0: automatic, the largest |R_n| drawn
  // 0.6 r̄ wide (r̄ the mean disk radius).
  double force_line_scale = 0;
  bool draw_wall_forces = true;  // disk–wall and disk–piston forces, centre to contact point
  bool draw_necks = true;        // every neck as a thin line (under its force line)
  bool draw_walls = true;        // walls and the piston as lines
  bool draw_box = true;          // outline of the periodic box (dashed seams)
  bool draw_periodic_images = true;  // disks and lines across the seam on both sides
  bool colour_by_speed = false;      // disk fill from disk_fill (at rest) to fast (at max |v|)
  double outline_px = 1.0;           // disk outline width [px]
  double neck_px = 2.0;              // neck line width [px]
  double wall_px = 2.0;              // wall line width [px]; the piston is drawn 1.5 times wider
  Rgb background{1.0, 1.0, 1.0};
  Rgb disk_fill{0.85, 0.85, 0.85};
  Rgb disk_outline{0.4, 0.4, 0.4};
  Rgb fast{0.95, 0.55, 0.1};
  Rgb compressive{0.8, 0.05, 0.05};  // R_n > 0
  Rgb tensile{0.1, 0.3, 0.9};        // R_n < 0 (a neck under tension)
  Rgb neck{0.15, 0.6, 0.15};
  Rgb wall{0.0, 0.0, 0.0};
  Rgb box{0.45, 0.45, 0.45};
};

// The map from the World to the picture: the rectangle [x_min, x_max] × [y_min, y_max] shown,
// scaled by `scale` pixels per length, surrounded by the margin. With a periodic x boundary the
// view spans [0, L_x); otherwise the disks' extent. In y it spans the disks, the horizontal walls
// and the piston.
struct RenderView {
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;  // [length]
  double scale = 1.0;                                         // [px/length]
  double margin_px = 0.0;
  int width_px = 1, height_px = 1;
  // Pixel coordinates (x right, y down, origin at the picture's top-left corner) of a point.
  Vec2 to_pixel(Vec2 p) const;
};

RenderView render_view(const World& world, const RenderSettings& settings);
// The view of the extent [x_lo, x_hi] × [y_lo, y_hi] [length] at settings.width_px (an empty
// extent: [0, 1] in x; a single height or none: a square around it), as render_view makes it
// from the World's extent; shared with the 3D picture (render_png_3d.hpp).
RenderView fit_render_view(double x_lo, double x_hi, double y_lo, double y_hi,
                           const RenderSettings& settings);

// Draws the World into a PNG at `path` (written to path.tmp, then renamed). Throws
// std::runtime_error if the file cannot be written, std::invalid_argument for a picture Cairo
// cannot hold (over 32767 px).
void render_png(const World& world, const std::string& path, const RenderSettings& settings = {});

}  // namespace compacta
