#include "integrate_3d.hpp"

#include <algorithm>
#include <cmath>

namespace compacta {

namespace {

// The external force on body b besides the contacts: its applied force and its weight [force].
Vec3 external_force(const BodyInfo3& info, const WorldSettings& settings) {
  Vec3 force = info.force;
  if (info.feels_gravity) force += info.mass * Vec3{settings.gravity.x, settings.gravity.y, 0.0};
  return force;
}

// c wrapped into [0, L): floor, then the round-off at the seam (c slightly below 0 gives L).
double wrap(double c, double period) {
  c -= period * std::floor(c / period);
  if (c >= period) c -= period;
  return c;
}

}  // namespace

void integrate_external_forces(Bodies3& bodies, const WorldSettings& settings) {
  const double dt = settings.time_step;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const BodyInfo3& info = bodies.info[b];
    const BodyMass3& m = bodies.mass[b];
    BodyVelocity3& v = bodies.velocity[b];
    v.v += dt * hadamard(m.inv_mass, external_force(info, settings));
    v.w += dt * m.inv_inertia * info.torque;
  }
}

void integrate_positions(Bodies3& bodies, const WorldSettings& settings, const Periodicity3& box) {
  const double dt = settings.time_step;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    if (bodies.info[b].kind == BodyKind::wall) continue;
    BodyPose3& p = bodies.pose[b];
    const BodyVelocity3& v = bodies.velocity[b];
    p.x += dt * v.v;
    p.q = normalised(rotation(dt * v.w) * p.q);
    if (bodies.is_sphere(b)) {
      if (box.x) p.x.x = wrap(p.x.x, box.period_x);
      if (box.z) p.x.z = wrap(p.x.z, box.period_z);
    }
  }
}

void alert_extensions(const Bodies3& bodies, const WorldSettings& settings, double floor,
                      std::vector<Vec3>& free_velocity, std::vector<double>& extension) {
  const double dt = settings.time_step;
  free_velocity.resize(bodies.size());
  extension.resize(bodies.size());
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    free_velocity[b] = bodies.velocity[b].v;
    const Vec3 force = external_force(bodies.info[b], settings);
    const double kick = norm(dt * hadamard(bodies.mass[b].inv_mass, force));
    extension[b] = std::max({floor, 2.0 * dt * kick, dt * norm(bodies.velocity[b].v)});
  }
}

double max_speed(const Bodies3& bodies) {
  double s = 0.0;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const BodyVelocity3& v = bodies.velocity[b];
    s = std::max(s, norm(v.v) + bodies.mass[b].radius * norm(v.w));
  }
  return s;
}

}  // namespace compacta
