#include "pile_scene.hpp"

#include <cmath>

#include "rng.hpp"

namespace compacta::bench {

std::vector<Vec2> pile_centres(const PileSettings& s) {
  // The peers' formulas, ncol = floor((W − 2R − 0.1)/P) = 89 for W = 100.
  const int columns = static_cast<int>(std::floor((s.width - 2.0 * s.radius - 0.1) / s.pitch));
  Rng rng(12345);  // SplitMix64, the peers' generator and seed
  std::vector<Vec2> c;
  c.reserve(static_cast<std::size_t>(s.count));
  for (int k = 0; k < s.count; ++k) {
    const int row = k / columns;
    const int col = k % columns;
    const double jx = (2.0 * rng.uniform() - 1.0) * s.jitter;
    const double jy = (2.0 * rng.uniform() - 1.0) * s.jitter;
    c.push_back({-0.5 * s.width + s.radius + 0.05 + s.pitch * col + jx,
                 s.radius + 0.05 + s.pitch * row + jy});
  }
  return c;
}

WorldSettings pile_world_settings(const PileSettings& s) {
  WorldSettings ws;
  ws.time_step = s.time_step;
  ws.gravity = {0.0, -s.gravity};
  ws.particle_material = {.friction = s.friction};
  ws.alert_distance = s.alert_distance;
  // A fixed number of sweeps: the rule (M11) is tested only at the cap, which is then reached.
  ws.solver.tolerance = 1e-300;
  ws.solver.min_sweeps = s.sweeps;
  ws.solver.max_sweeps = s.sweeps;
  ws.solver.method = s.method;
  ws.solver.threads = s.threads;
  ws.solver.order = s.order;
  // Box2D and Siconos are compared at a fixed number of plain sweeps.
  ws.solver.acceleration = SolverAcceleration::none;
  return ws;
}

void build_pile(World& world, const PileSettings& s) {
  for (const Vec2 c : pile_centres(s)) {
    world.add_disk({.position = c, .radius = s.radius, .density = 1.0});
  }
  const Material wall{.friction = s.friction};
  world.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}, .material = wall});
  world.add_wall({.point = {-0.5 * s.width, 0.0}, .normal = {1.0, 0.0}, .material = wall});
  world.add_wall({.point = {0.5 * s.width, 0.0}, .normal = {-1.0, 0.0}, .material = wall});
}

}  // namespace compacta::bench
