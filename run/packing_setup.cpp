#include "packing_setup.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "packing_csv.hpp"

namespace compacta {

WorldSettings world_settings(const Scenario& s, double period_x) {
  WorldSettings ws;
  ws.time_step = s.time_step;
  ws.gravity = {0.0, -s.gravity};
  ws.periodic_x = true;
  ws.period_x = period_x;
  ws.particle_material = s.particles;
  ws.neck_formation = s.neck_formation;
  if (s.protocol.kind == ProtocolKind::vmin) {
    // V_min (paper Sec. 2): cohesion and rolling friction off, Coulomb friction kept.
    ws.particle_material.cohesion_force = 0.0;
    ws.particle_material.rolling_friction = 0.0;
  }
  ws.alert_distance = s.solver_alert_distance * s.packing.radius;  // [r] → [length]
  ws.solver = s.solver;
  ws.solver.seed = s.solver.seed != 0 ? s.solver.seed : s.seed;
  return ws;
}

double ballistic_period_x(const Scenario& s) {
  if (!(s.box.aspect_ratio > 0.0)) return s.box.period_x;
  // N π r² = ν L_x L_y with L_y = AR · L_x.
  const auto& p = s.packing;
  return std::sqrt(p.count * std::numbers::pi * p.radius * p.radius /
                   (kBallisticSolidFraction * s.box.aspect_ratio));
}

Packing make_initial_packing(const Scenario& s) {
  const auto& p = s.packing;
  switch (p.kind) {
    case PackingKind::ballistic: {
      return ballistic_deposit({.count = p.count,
                                .radius = p.radius,
                                .period_x = ballistic_period_x(s),
                                .capture_distance = p.capture_distance,
                                .seed = s.seed});
    }
    case PackingKind::fractal:
      return fractal_packing({.levels = p.fractal_levels,
                              .generator_side = p.fractal_generator,
                              .base_block = p.fractal_base_block,
                              .radius = p.radius,
                              .tiles_x = p.fractal_tiles_x,
                              .tiles_y = p.fractal_tiles_y});
    case PackingKind::file:
      return read_packing_csv(std::filesystem::path(s.source_dir) / p.file);
  }
  return {};
}

scenes::CompactionBox place_packing(World& world, const Scenario& s, const Packing& packing) {
  scenes::CompactionBox box;
  double top = 0.0;
  double mass = 0.0;
  for (std::size_t k = 0; k < packing.centres.size(); ++k) {
    const double r = packing.radii[k];
    box.disks.push_back(world.add_disk(
        {.position = packing.centres[k], .radius = r, .density = s.packing.density}));
    mass += world.mass(box.disks.back());
    top = std::max(top, packing.centres[k].y + r);
  }
  box.floor = world.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}, .material = s.floor});
  const double piston_mass = s.piston.mass > 0.0 ? s.piston.mass : s.piston.mass_ratio * mass;
  box.piston = world.add_piston({.y = top,
                                 .mass = piston_mass,
                                 .drive = PistonDrive::force,
                                 .force = 0.0,
                                 .feels_gravity = true,
                                 .material = s.piston_material});
  world.form_necks(0.5 * s.particles.cohesion_range);
  return box;
}

}  // namespace compacta
