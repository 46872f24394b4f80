#include "world_3d.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "integrate_3d.hpp"
#include "world_checks.hpp"

namespace compacta {

World3::World3(const WorldSettings& settings, double period_z)
    : settings_(settings), rng_(settings.solver.seed) {
  validate(settings);
  require(period_z >= 0, "periodic L_z must be >= 0 (0: not periodic)");
  require(settings.solver.acceleration == SolverAcceleration::none,
          "3D: no solver acceleration is implemented (solver.acceleration = none)");
  box_ = {settings.periodic_x, period_z > 0, settings.periodic_x ? settings.period_x : 0.0,
          period_z};
}

BodyId World3::add_sphere(const SphereDef& d) {
  require(d.radius > 0 && d.density > 0, "sphere radius and density must be > 0");
  const double m = d.density * 4.0 / 3.0 * std::numbers::pi * d.radius * d.radius * d.radius;
  const double inertia = 0.4 * m * d.radius * d.radius;
  BodyInfo3 info;
  info.kind = BodyKind::disk;
  info.mass = m;
  info.inertia = inertia;
  Vec3 x = d.position;
  if (box_.x) x.x -= box_.period_x * std::floor(x.x / box_.period_x);
  if (box_.z) x.z -= box_.period_z * std::floor(x.z / box_.period_z);
  return {bodies_.add({d.velocity, d.angular_velocity},
                      {{1 / m, 1 / m, 1 / m}, 1 / inertia, d.radius},
                      {x, normalised(d.orientation)}, info)};
}

BodyId World3::add_plane(const PlaneDef& d) {
  const double len = norm(d.normal);
  require(len > 0, "plane normal must be non-zero");
  validate(d.material);
  BodyInfo3 info;
  info.kind = BodyKind::wall;
  info.normal = (1.0 / len) * d.normal;
  require((!box_.x || info.normal.x == 0.0) && (!box_.z || info.normal.z == 0.0),
          "with a periodic x or z boundary planes must be horizontal");
  info.material = d.material;
  info.feels_gravity = false;
  return {bodies_.add({}, {}, {d.point, {}}, info)};
}

BodyId World3::add_piston(const PistonDef& d) {
  require(d.mass > 0, "piston mass must be > 0");
  validate(d.material);
  BodyInfo3 info;
  info.kind = BodyKind::piston;
  info.mass = d.mass;
  info.normal = {0.0, -1.0, 0.0};
  info.material = d.material;
  info.feels_gravity = d.feels_gravity;
  const BodyId id{bodies_.add({}, {}, {{0.0, d.y, 0.0}, {}}, info)};
  if (d.drive == PistonDrive::force) {
    set_piston_force(id, d.force);
  } else {
    set_piston_velocity(id, d.velocity);
  }
  return id;
}

void World3::set_external_force(BodyId b, Vec3 force, Vec3 torque) {
  bodies_.info[b.index].force = force;
  bodies_.info[b.index].torque = torque;
}

void World3::set_piston_force(BodyId p, double force) {
  BodyInfo3& info = bodies_.info[p.index];
  require(info.kind == BodyKind::piston, "not a piston");
  info.drive = PistonDrive::force;
  info.force = {0.0, -force, 0.0};
  bodies_.mass[p.index].inv_mass = {0.0, 1.0 / info.mass, 0.0};
}

void World3::set_piston_velocity(BodyId p, double velocity_y) {
  BodyInfo3& info = bodies_.info[p.index];
  require(info.kind == BodyKind::piston, "not a piston");
  info.drive = PistonDrive::velocity;
  info.force = {};
  info.feels_gravity = false;
  bodies_.mass[p.index].inv_mass = {};  // infinite mass: contacts cannot change its velocity
  bodies_.velocity[p.index].v = {0.0, velocity_y, 0.0};
}

void World3::set_velocity(BodyId b, Vec3 v, Vec3 w) {
  bodies_.velocity[b.index] = {v, w};
}

void World3::find_contacts(double alert) {
  search_.find(bodies_, {alert, box_}, candidates_);
}

void World3::find_contacts_per_pair(double alert) {
  alert_extensions(bodies_, settings_, 0.25 * alert, free_velocity_, extension_);
  search_.find(bodies_, {alert, box_, settings_.time_step, extension_}, candidates_);
}

NeckEvents World3::update_contacts() {
  return contacts_.update(candidates_, bodies_, settings_, box_);
}

void World3::find_closing_pairs() {
  contacts_.find_closing_pairs(search_, bodies_, free_velocity_, extension_, settings_, box_,
                               added_);
}

void World3::insert_added() {
  contacts_.insert(added_, bodies_, settings_, box_);
}

void World3::move_bodies() {
  integrate_positions(bodies_, settings_, box_);
}

void World3::warm_start() {
  contacts_.warm_start(bodies_, settings_.solver.warm_start);
}

void World3::store_forces() {}

std::vector<ContactView3> World3::contacts() const {
  std::vector<ContactView3> out;
  out.reserve(contacts_.size());
  const auto rows = contacts_.rows();
  const auto info = contacts_.info();
  const double dt = settings_.time_step;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ContactRow3& r = rows[k];
    ContactView3 v;
    v.a = {r.i};
    v.b = {r.j};
    v.normal = r.n;
    if (bodies_.is_sphere(r.i)) {
      v.point = bodies_.pose[r.i].x + (r.ri + 0.5 * info[k].gap) * r.n;
    } else {
      v.point = bodies_.pose[r.j].x - (r.rj + 0.5 * info[k].gap) * r.n;
    }
    v.gap = info[k].gap;
    v.force_n = r.pn / dt;
    v.force_t = (1.0 / dt) * r.pt;
    v.torque_r = (1.0 / dt) * r.pr;
    v.torque_o = r.po / dt;
    v.state = r.state;
    v.neck = info[k].neck;
    out.push_back(v);
  }
  return out;
}

Vec3 World3::contact_force_on(BodyId b) const {
  Vec3 f{};
  const double dt = settings_.time_step;
  for (const ContactRow3& r : contacts_.rows()) {
    const Vec3 fj = (1.0 / dt) * (r.pn * r.n + r.pt);
    if (r.j == b.index) f += fj;
    if (r.i == b.index) f -= fj;
  }
  return f;
}

Vec3 World3::contact_torque_on(BodyId b) const {
  Vec3 t{};
  const double dt = settings_.time_step;
  for (const ContactRow3& r : contacts_.rows()) {
    const Vec3 couple = r.pr + r.po * r.n;
    const Vec3 arm = cross(r.n, r.pt);  // the torque of P_t at −r_j n (on j) and +r_i n (on i)
    if (r.j == b.index) t += (1.0 / dt) * (couple - r.rj * arm);
    if (r.i == b.index) t -= (1.0 / dt) * (couple + r.ri * arm);
  }
  return t;
}

}  // namespace compacta
