#include "integrate.hpp"

#include <algorithm>
#include <cmath>

namespace compacta {

void integrate_external_forces(Bodies& bodies, const WorldSettings& settings) {
  const double dt = settings.time_step;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const BodyInfo& info = bodies.info[b];
    const BodyMass& m = bodies.mass[b];
    BodyVelocity& v = bodies.velocity[b];
    Vec2 force = info.force;
    if (info.feels_gravity) force += info.mass * settings.gravity;
    v.v += dt * hadamard(m.inv_mass, force);
    v.w += dt * m.inv_inertia * info.torque;
  }
}

void integrate_positions(Bodies& bodies, const WorldSettings& settings) {
  const double dt = settings.time_step;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    if (bodies.info[b].kind == BodyKind::wall) continue;
    BodyPose& p = bodies.pose[b];
    const BodyVelocity& v = bodies.velocity[b];
    p.x += dt * v.v;
    p.angle += dt * v.w;
    if (settings.periodic_x && bodies.is_disk(b)) {
      p.x.x -= settings.period_x * std::floor(p.x.x / settings.period_x);
      if (p.x.x >= settings.period_x) p.x.x -= settings.period_x;  // round-off at the seam
    }
  }
}

void alert_extensions(const Bodies& bodies, const WorldSettings& settings, double floor,
                      std::vector<Vec2>& free_velocity, std::vector<double>& extension) {
  const double dt = settings.time_step;
  free_velocity.resize(bodies.size());
  extension.resize(bodies.size());
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const BodyInfo& info = bodies.info[b];
    Vec2 force = info.force;
    if (info.feels_gravity) force += info.mass * settings.gravity;
    free_velocity[b] = bodies.velocity[b].v;
    const double kick = length(dt * hadamard(bodies.mass[b].inv_mass, force));
    extension[b] = std::max({floor, 2.0 * dt * kick, dt * length(bodies.velocity[b].v)});
  }
}

double max_speed(const Bodies& bodies) {
  double s = 0.0;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const BodyVelocity& v = bodies.velocity[b];
    s = std::max(s, length(v.v) + bodies.mass[b].radius * std::abs(v.w));
  }
  return s;
}

}  // namespace compacta
