#include "scenes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "packings.hpp"

namespace compacta::scenes {

std::vector<Vec2> ballistic_deposit(const BallisticDepositSettings& s) {
  return compacta::ballistic_deposit(
             {.count = s.count, .radius = s.radius, .period_x = s.period_x, .seed = s.seed})
      .centres;
}

CompactionBox make_compaction_box(World& world, const std::vector<Vec2>& centres,
                                  const CompactionBoxSettings& s) {
  CompactionBox box;
  double top = 0.0;
  for (const Vec2 c : centres) {
    box.disks.push_back(world.add_disk({.position = c, .radius = s.radius, .density = s.density}));
    top = std::max(top, c.y + s.radius);
  }
  box.floor = world.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}});
  box.piston = world.add_piston({.y = top,
                                 .mass = s.piston_mass,
                                 .drive = PistonDrive::force,
                                 .force = s.piston_stress * world.settings().period_x});
  world.form_necks(s.touch_gap);
  return box;
}

double solid_fraction(const World& world, const CompactionBox& box) {
  double area = 0.0;
  for (const BodyId d : box.disks) area += std::numbers::pi * world.radius(d) * world.radius(d);
  const double height = world.position(box.piston).y - world.position(box.floor).y;
  return area / (height * world.settings().period_x);
}

}  // namespace compacta::scenes
