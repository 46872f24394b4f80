// Pictures of a World (run/render_png.hpp), read back pixel by pixel with Cairo's PNG reader.
// The scene has one contact of each kind whose force is known exactly from statics: a stacked
// pair on the floor (the upper disk's weight mg = π compresses their contact, the floor carries
// 2π), a pair hanging from a cohesive ceiling (the lower disk's weight stretches their neck,
// R_n = −π), a necked pair side by side on the floor (no force between them) and a disk on the
// periodic seam. The picture must show each in its colour, with line widths ∝ |R_n|.
#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <string>

#include "render_png.hpp"
#include "world.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

constexpr double kPeriod = 20.0;

struct Scene {
  World world;
  BodyId floor_low, floor_high;  // the stacked pair at x = 3
  BodyId hung_top, hung_bottom;  // the pair hanging from the ceiling at x = 9
  BodyId side_left, side_right;  // the necked pair at x = 13, 15
  BodyId seam;                   // x = 19.5, half of it across the seam
  BodyId free;                   // alone in the air at (16, 6), moving
};

WorldSettings scene_settings() {
  WorldSettings ws;
  ws.time_step = 1e-2;
  ws.gravity = {0.0, -1.0};
  ws.periodic_x = true;
  ws.period_x = kPeriod;
  ws.particle_material = {.friction = 0.5, .cohesion_force = 10.0, .cohesion_range = 1e-2};
  ws.solver.tolerance = 1e-12;
  ws.solver.max_sweeps = 100000;
  return ws;
}

Scene make_scene() {
  Scene s{World(scene_settings()), {}, {}, {}, {}, {}, {}, {}, {}};
  World& w = s.world;
  w.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}, .material = {.friction = 0.5}});
  w.add_wall({.point = {0.0, 10.0},
              .normal = {0.0, -1.0},
              .material = {.friction = 0.5, .cohesion_force = 10.0, .cohesion_range = 1e-2}});
  s.floor_low = w.add_disk({.position = {3.0, 1.0}});
  s.floor_high = w.add_disk({.position = {3.0, 3.0}});
  s.hung_top = w.add_disk({.position = {9.0, 9.0}});
  s.hung_bottom = w.add_disk({.position = {9.0, 7.0}});
  s.side_left = w.add_disk({.position = {13.0, 1.0}});
  s.side_right = w.add_disk({.position = {15.0, 1.0}});
  s.seam = w.add_disk({.position = {19.5, 1.0}});
  s.free = w.add_disk({.position = {16.0, 6.0}, .velocity = {1.0, 0.0}});
  w.form_necks(1e-9);
  for (int k = 0; k < 5; ++k) w.step();
  return s;
}

// A PNG read back by Cairo; pixels as 8-bit RGB.
class Picture {
 public:
  explicit Picture(const std::string& path)
      : surface_(cairo_image_surface_create_from_png(path.c_str()), cairo_surface_destroy) {}
  bool ok() const { return cairo_surface_status(surface_.get()) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_.get()); }
  int height() const { return cairo_image_surface_get_height(surface_.get()); }
  // Colour of the pixel containing the pixel-space point p (opaque, so no premultiplication).
  Rgb at(Vec2 p) const {
    const int x = static_cast<int>(std::floor(p.x));
    const int y = static_cast<int>(std::floor(p.y));
    const unsigned char* data = cairo_image_surface_get_data(surface_.get());
    const int stride = cairo_image_surface_get_stride(surface_.get());
    std::uint32_t argb;
    std::memcpy(&argb, data + y * stride + 4 * x, 4);
    return {((argb >> 16) & 0xffu) / 255.0, ((argb >> 8) & 0xffu) / 255.0, (argb & 0xffu) / 255.0};
  }

 private:
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface_;
};

bool same(Rgb a, Rgb b) {
  constexpr double tol = 2.5 / 255.0;  // 8-bit rounding of the drawn colour
  return std::abs(a.r - b.r) < tol && std::abs(a.g - b.g) < tol && std::abs(a.b - b.b) < tol;
}

std::string str(Rgb c) {
  return "(" + std::to_string(c.r) + ", " + std::to_string(c.g) + ", " + std::to_string(c.b) + ")";
}

#define EXPECT_COLOUR(picture, world_point, colour)                        \
  EXPECT_TRUE(same((picture).at(view.to_pixel(world_point)), (colour)))    \
      << "at (" << (world_point).x << ", " << (world_point).y << "): got " \
      << str((picture).at(view.to_pixel(world_point))) << ", expected " << str(colour)

class RenderPng : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("compacta_png_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// 400 px for the 20 r wide box: 20 px per radius, the view 0 ≤ y ≤ 10 (floor to ceiling).
RenderSettings small_picture() {
  RenderSettings s;
  s.width_px = 420;
  s.margin_px = 10;
  return s;
}

// Prediction: the view spans the periodic box in x and floor to ceiling in y; the PNG has the
// width asked for and the height of that aspect ratio, in the header as in the decoded image.
TEST_F(RenderPng, PictureHasTheSizeOfTheBoxAtTheAskedWidth) {
  const Scene s = make_scene();
  const RenderSettings settings = small_picture();
  const RenderView view = render_view(s.world, settings);
  EXPECT_EQ(view.x_min, 0.0);
  EXPECT_EQ(view.x_max, kPeriod);
  EXPECT_NEAR(view.y_min, 0.0, 1e-12);  // the floor disks' bottoms, to round-off
  EXPECT_EQ(view.y_max, 10.0);
  EXPECT_EQ(view.scale, 20.0);
  EXPECT_EQ(view.height_px, 220);
  const std::string path = file("scene.png");
  render_png(s.world, path, settings);
  std::ifstream f(path, std::ios::binary);
  unsigned char header[24] = {};
  f.read(reinterpret_cast<char*>(header), sizeof(header));
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(std::memcmp(header, signature, 8), 0);
  EXPECT_EQ(std::memcmp(header + 12, "IHDR", 4), 0);
  auto be32 = [&](int o) {
    return (header[o] << 24) | (header[o + 1] << 16) | (header[o + 2] << 8) | header[o + 3];
  };
  EXPECT_EQ(be32(16), 420);
  EXPECT_EQ(be32(20), 220);
  const Picture p(path);
  ASSERT_TRUE(p.ok());
  EXPECT_EQ(p.width(), 420);
  EXPECT_EQ(p.height(), 220);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

// Prediction: with the automatic scale the largest force (2π, on the floor under the stack and
// on the ceiling above the hanging pair) is drawn 0.6 r = 12 px wide, so the stack's contact
// (R_n = π) is a 6 px compressive line and the hanging neck (R_n = −π) a 6 px tensile one; the
// force-free neck between the side-by-side pair is a thin neck line; a lone disk's centre is
// disk grey, empty space is background; the seam disk shows on both sides of the box.
TEST_F(RenderPng, DisksForcesAndNecksHaveTheirColoursAndWidths) {
  const Scene s = make_scene();
  const World& w = s.world;
  // The statics the picture is checked against.
  const double weight = std::numbers::pi;
  bool stack_seen = false, hang_seen = false, side_seen = false;
  for (const ContactView& c : w.contacts()) {
    if (c.a == s.floor_low && c.b == s.floor_high) {
      EXPECT_NEAR(c.force_n, weight, 1e-9);
      stack_seen = true;
    }
    if (c.a == s.hung_top && c.b == s.hung_bottom) {
      EXPECT_NEAR(c.force_n, -weight, 1e-9);
      EXPECT_TRUE(c.neck);
      hang_seen = true;
    }
    if (c.a == s.side_left && c.b == s.side_right) {
      EXPECT_NEAR(c.force_n, 0.0, 1e-9);
      EXPECT_TRUE(c.neck);
      side_seen = true;
    }
  }
  ASSERT_TRUE(stack_seen && hang_seen && side_seen);

  const RenderSettings settings = small_picture();
  const RenderView view = render_view(w, settings);
  const std::string path = file("scene.png");
  render_png(w, path, settings);
  const Picture p(path);
  ASSERT_TRUE(p.ok());

  EXPECT_COLOUR(p, w.position(s.free), settings.disk_fill);
  EXPECT_COLOUR(p, (Vec2{6.0, 5.0}), settings.background);
  EXPECT_COLOUR(p, (Vec2{3.0, 1.5}), settings.compressive);  // stack contact, in the lower disk
  EXPECT_COLOUR(p, (Vec2{3.0, 0.5}), settings.compressive);  // floor under the stack
  EXPECT_COLOUR(p, (Vec2{9.0, 7.5}), settings.tensile);      // neck holding the lower disk
  EXPECT_COLOUR(p, (Vec2{9.0, 9.5}), settings.tensile);      // ceiling holding both
  EXPECT_COLOUR(p, (Vec2{14.0, 1.0}), settings.neck);        // neck without force
  EXPECT_COLOUR(p, (Vec2{13.5, 1.0 + 0.15}), settings.disk_fill);  // 3 px beside it
  EXPECT_COLOUR(p, (Vec2{0.25, 1.0}), settings.disk_fill);         // image of the seam disk
  EXPECT_COLOUR(p, (Vec2{19.75, 1.0}), settings.disk_fill);        // the seam disk itself

  // Widths: count the fully force-coloured pixels on a row across each vertical line.
  auto width_px = [&](double y, Rgb colour) {
    int n = 0;
    for (double x = 1.0; x < 5.0; x += 1.0 / view.scale) {
      if (same(p.at(view.to_pixel({x + 0.5 / view.scale, y})), colour)) ++n;
    }
    return n;
  };
  EXPECT_EQ(width_px(1.5, settings.compressive), 6);
  EXPECT_EQ(width_px(0.5, settings.compressive), 12);
}

// Prediction: without periodic images the part of the seam disk that lies beyond x = 0 is not
// drawn (background), without force drawing only the neck lines remain, and an explicit
// scale sets the width: 0.2 length per unit force gives the stack's π a 0.2π r ≈ 12.6 px line.
TEST_F(RenderPng, SettingsSwitchImagesForcesAndScale) {
  const Scene s = make_scene();
  RenderSettings settings = small_picture();
  settings.draw_periodic_images = false;
  settings.draw_forces = false;
  const RenderView view = render_view(s.world, settings);
  render_png(s.world, file("plain.png"), settings);
  const Picture plain(file("plain.png"));
  ASSERT_TRUE(plain.ok());
  EXPECT_COLOUR(plain, (Vec2{0.25, 1.0}), settings.background);
  EXPECT_COLOUR(plain, (Vec2{9.0, 7.5}), settings.neck);  // the neck lines stay
  EXPECT_COLOUR(plain, (Vec2{3.0, 1.5}), settings.neck);

  settings = small_picture();
  settings.force_line_scale = 0.2;
  render_png(s.world, file("scaled.png"), settings);
  const Picture scaled(file("scaled.png"));
  ASSERT_TRUE(scaled.ok());
  const double half = 0.5 * 0.2 * std::numbers::pi;  // half width of the stack's line [length]
  EXPECT_COLOUR(scaled, (Vec2{3.0 + half - 0.1, 1.5}), settings.compressive);
  EXPECT_COLOUR(scaled, (Vec2{3.0 + half + 0.1, 1.5}), settings.disk_fill);
}

// Prediction: coloured by speed, the fastest disk (the free one, |v| = 1) is filled with the
// `fast` colour and a disk at rest with the rest colour.
TEST_F(RenderPng, SpeedColouringMarksTheFastestDisk) {
  const Scene s = make_scene();
  RenderSettings settings = small_picture();
  settings.colour_by_speed = true;
  const RenderView view = render_view(s.world, settings);
  render_png(s.world, file("speed.png"), settings);
  const Picture p(file("speed.png"));
  ASSERT_TRUE(p.ok());
  EXPECT_COLOUR(p, s.world.position(s.free), settings.fast);
  EXPECT_COLOUR(p, (Vec2{19.75, 1.0}), settings.disk_fill);
}

// Prediction: a picture that cannot be written (no such directory) is an error.
TEST_F(RenderPng, UnwritablePathThrows) {
  const Scene s = make_scene();
  EXPECT_THROW(render_png(s.world, file("missing/scene.png"), small_picture()), std::runtime_error);
}

}  // namespace
}  // namespace compacta
