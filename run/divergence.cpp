#include "divergence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "observables.hpp"

namespace compacta {

namespace {

bool finite(Vec2 v) {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

std::string format(const char* f, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

// The most kinetic energy cohesion can release: each neck pulls its pair together by at most
// d_c with at most F_c, once per neck that ever existed (formed since, or at the start: at most
// three per disk in a 2D packing of equal disks, six contacts shared by two).
double cohesive_energy_bound(const World& world, const scenes::CompactionBox& box,
                             const Scenario& s) {
  double fc_dc = s.particles.cohesion_force * s.particles.cohesion_range;
  fc_dc = std::max(fc_dc, s.floor.cohesion_force * s.floor.cohesion_range);
  fc_dc = std::max(fc_dc, s.piston_material.cohesion_force * s.piston_material.cohesion_range);
  const double necks = static_cast<double>(world.run_stats().necks_formed) +
                       3.0 * static_cast<double>(box.disks.size()) + 2.0;
  return fc_dc * necks;
}

}  // namespace

std::string divergence(const World& world, const scenes::CompactionBox& box, const Scenario& s,
                       const RunState& state) {
  const double y = world.position(box.piston).y;
  if (!std::isfinite(y) || !std::isfinite(world.velocity(box.piston).y)) {
    return "the piston position is not finite";
  }
  if (!std::isfinite(world.last_step().residual)) return "the solver residual is not finite";
  const double r = s.packing.radius;
  if (y < 0.0) return "the piston passed the floor";
  for (const BodyId d : box.disks) {
    const Vec2 x = world.position(d);
    if (!finite(x) || !finite(world.velocity(d)) || !std::isfinite(world.angular_velocity(d))) {
      return "a particle position or velocity is not finite";
    }
    if (x.y < -r || x.y > y + r) return "a particle left the box between floor and piston";
  }
  const double nu = solid_fraction(world, box);
  if (!(nu > 0.0 && nu < 1.0)) {
    return format("the solid fraction %.6g is outside (0, 1): the disks overlap", nu);
  }
  // Rigid contacts only dissipate; what the particles gain beyond the work done on them (and
  // what cohesion can release) is a blow-up of the solver.
  const double kinetic = kinetic_energy(world, box).disks();
  const double supplied = state.piston_work + state.gravity_work;
  const double gained = kinetic - state.initial_kinetic;
  const double scale =
      std::abs(state.piston_work) + std::abs(state.gravity_work) + state.initial_kinetic + kinetic;
  if (!std::isfinite(kinetic) ||
      gained - supplied > 1e-6 * scale + cohesive_energy_bound(world, box, s)) {
    return format(
        "the kinetic energy grew by %.6g, more than the work done on the particles "
        "(%.6g)",
        gained, supplied);
  }
  return "";
}

}  // namespace compacta
