// A picture of a World3 state (issue 14; PNG drawn with Cairo): the side view of a slice of the
// box, the 3D counterpart of render_png (render_png.hpp). The view looks along −z at the x–y
// plane (x right, y up): the spheres whose centres lie in the slab |z − z0| < w are drawn as
// their sections by the plane z = z0, discs of radius √(r² − (z − z0)²) (a sphere of the slab
// that does not reach the plane, possible when w > r, is left out), filled by depth from
// `near_fill` (z = z0 + w, towards the viewer) to `far_fill` (z = z0 − w); the contacts of the
// slice, those whose contact point lies in the slab, as lines between the projected centres (to
// the contact point for the floor and the piston) of width ∝ |R_n|, compression and neck tension
// in the 2D colours; the floor and the piston as lines; the periodic box in x dashed.
// Conventions: docs/formats-vtk-png.md ("3D").
#pragma once

#include <string>

#include "render_png.hpp"
#include "world_3d.hpp"

namespace compacta {

struct RenderSettings3 {
  // Size, margins, line widths, force scale and the 2D colours (disk_fill, disk_outline, neck,
  // compressive, tensile, wall, box, background); colour_by_speed is not used in 3D.
  RenderSettings picture{};
  bool centre_slice = true;         // z0 = L_z/2 (periodic z) or the middle of the spheres' z range
  double slice_z = 0.0;             // z0 [length] when centre_slice is false
  double slice_half_width = 0;      // w [length]; 0: the mean sphere radius r̄
  Rgb near_fill{0.93, 0.93, 0.93};  // fill of a sphere at z = z0 + w
  Rgb far_fill{0.55, 0.55, 0.6};    // fill of a sphere at z = z0 − w
};

// The view: x in [0, L_x] with a periodic x boundary (else the spheres' extent), y over the
// spheres, the floor and the piston (render_png.hpp fit_render_view).
RenderView render_view(const World3& world, const RenderSettings3& settings);

// Draws the slice into a PNG at `path` (path.tmp, then renamed). Throws std::runtime_error if the
// file cannot be written, std::invalid_argument for a picture over 32767 px.
void render_png(const World3& world, const std::string& path, const RenderSettings3& settings = {});

}  // namespace compacta
