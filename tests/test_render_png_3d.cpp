// The 3D picture (run/render_png_3d.hpp): written atomically, of the size render_view gives,
// not blank, with the compressive force colour present in a loaded deposit; the slab filter
// (a sphere outside |z − z0| < w leaves the picture as without it).
#include "render_png_3d.hpp"

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "compaction_box_3d.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

std::string temp_png(const std::string& name) {
  return (fs::temp_directory_path() /
          ("compacta_png3_" + name + "_" + std::to_string(getpid()) + ".png"))
      .string();
}

struct Picture {
  int width = 0, height = 0;
  long non_background = 0;  // pixels not white
  long left = 0;            // of them in the left half
  long compressive = 0;     // pixels of the compressive colour (red dominant)
};

Picture read_png(const std::string& path) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
  Picture p;
  if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
    cairo_surface_flush(s);
    p.width = cairo_image_surface_get_width(s);
    p.height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < p.height; ++y) {
      for (int x = 0; x < p.width; ++x) {
        const auto px = *reinterpret_cast<const std::uint32_t*>(data + y * stride + 4 * x);
        const int r = (px >> 16) & 0xff, g = (px >> 8) & 0xff, b = px & 0xff;
        if (r != 255 || g != 255 || b != 255) {
          ++p.non_background;
          if (2 * x < p.width) ++p.left;
        }
        if (r > 150 && g < 60 && b < 60) ++p.compressive;
      }
    }
  }
  cairo_surface_destroy(s);
  return p;
}

WorldSettings settings(double side) {
  WorldSettings ws;
  ws.periodic_x = true;
  ws.period_x = side;
  ws.time_step = 1e-2;
  ws.gravity = {0.0, -1.0};
  ws.particle_material = {.friction = 0.3, .rolling_friction = 1.0, .cohesion_force = 1.0};
  ws.solver.tolerance = 1e-4;
  return ws;
}

TEST(RenderPng3D, DepositUnderThePistonIsDrawnWithItsForceNetwork) {
  const Packing3 p = ballistic_deposit_3d(
      {.count = 150, .radius = 1.0, .period_x = 10.0, .period_z = 10.0, .seed = 2});
  World3 world(settings(10.0), 10.0);
  const CompactionBox3 box = make_compaction_box(world, p, {.piston_stress = 1.0});
  for (int s = 0; s < 10; ++s) world.step();
  const std::string path = temp_png("deposit");
  RenderSettings3 rs;
  rs.picture.width_px = 400;
  render_png(world, path, rs);
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const RenderView v = render_view(world, rs);
  const Picture pic = read_png(path);
  EXPECT_EQ(pic.width, 400);
  EXPECT_EQ(pic.height, v.height_px);
  // The view spans the floor to the piston at 38 px per length (380 px over L_x = 10).
  EXPECT_DOUBLE_EQ(v.scale, 38.0);
  EXPECT_NEAR(v.y_min, 0.0, 1e-12);
  EXPECT_NEAR(v.y_max, world.position(box.piston).y, 0.1);
  const long area = static_cast<long>(pic.width) * pic.height;
  EXPECT_GT(pic.non_background, area / 10) << "blank picture";
  EXPECT_GT(pic.compressive, 50) << "no force lines";
  fs::remove(path);
}

TEST(RenderPng3D, OnlyTheSlabIsDrawn) {
  // One sphere in the slab around z0 = L_z/2 = 5 (w = r = 1), and the same picture with a
  // second sphere at z = 7.5 (and x = 7), outside it: the same pixels. With the slab moved onto
  // that sphere, the first one (x = 3) leaves the left half and the second one appears.
  auto picture = [](bool second, double z0) {
    World3 world(settings(10.0), 10.0);
    world.add_plane({});
    world.add_piston({.y = 10.0, .feels_gravity = false});
    world.add_sphere({.position = {3.0, 5.0, 5.0}});
    if (second) world.add_sphere({.position = {7.0, 5.0, 7.5}});
    RenderSettings3 rs;
    rs.picture.width_px = 200;
    rs.centre_slice = z0 < 0.0;
    rs.slice_z = z0;
    const std::string path = temp_png("slab");
    render_png(world, path, rs);
    const Picture p = read_png(path);
    fs::remove(path);
    return p;
  };
  const Picture one = picture(false, -1.0);
  const Picture two = picture(true, -1.0);
  const Picture moved = picture(true, 7.5);
  EXPECT_GT(one.non_background, 0);
  EXPECT_EQ(one.non_background, two.non_background);
  EXPECT_EQ(one.left, two.left);
  EXPECT_LT(moved.left, two.left);
  EXPECT_GT(moved.non_background - moved.left, two.non_background - two.left);
}

}  // namespace
}  // namespace compacta
