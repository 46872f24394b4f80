#include "compaction_box_3d.hpp"

#include <algorithm>
#include <stdexcept>

namespace compacta {

CompactionBox3 make_compaction_box(World3& world, const Packing3& p,
                                   const CompactionBox3Settings& s) {
  const Periodicity3& box = world.box();
  if (!box.x || !box.z || box.period_x != p.period_x || box.period_z != p.period_z) {
    throw std::invalid_argument("the World3 must be periodic with the packing's L_x and L_z");
  }
  CompactionBox3 out;
  double top = 0.0;
  for (std::size_t k = 0; k < p.centres.size(); ++k) {
    out.spheres.push_back(
        world.add_sphere({.position = p.centres[k], .radius = p.radii[k], .density = s.density}));
    top = std::max(top, p.centres[k].y + p.radii[k]);
  }
  out.floor = world.add_plane({.point = {}, .normal = {0.0, 1.0, 0.0}});
  out.piston = world.add_piston({.y = top,
                                 .mass = s.piston_mass,
                                 .drive = PistonDrive::force,
                                 .force = s.piston_stress * p.period_x * p.period_z});
  world.form_necks(s.touch_gap);
  return out;
}

}  // namespace compacta
