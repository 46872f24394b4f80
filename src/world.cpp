#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "integrate.hpp"
#include "world_checks.hpp"

namespace compacta {

World::World(const WorldSettings& settings) : settings_(settings), rng_(settings.solver.seed) {
  validate(settings);
}

BodyId World::add_disk(const DiskDef& d) {
  require(d.radius > 0 && d.density > 0, "disk radius and density must be > 0");
  const double m = d.density * std::numbers::pi * d.radius * d.radius;
  const double inertia = 0.5 * m * d.radius * d.radius;
  BodyInfo info;
  info.kind = BodyKind::disk;
  info.mass = m;
  info.inertia = inertia;
  Vec2 x = d.position;
  if (settings_.periodic_x) x.x -= settings_.period_x * std::floor(x.x / settings_.period_x);
  return {bodies_.add({d.velocity, d.angular_velocity},
                      {{1.0 / m, 1.0 / m}, 1.0 / inertia, d.radius}, {x, d.angle}, info)};
}

BodyId World::add_wall(const WallDef& d) {
  const double len = length(d.normal);
  require(len > 0, "wall normal must be non-zero");
  validate(d.material);
  BodyInfo info;
  info.kind = BodyKind::wall;
  info.normal = d.normal * (1.0 / len);
  require(!settings_.periodic_x || info.normal.x == 0.0,
          "with a periodic x boundary walls must be horizontal");
  info.material = d.material;
  info.feels_gravity = false;
  return {bodies_.add({}, {}, {d.point, 0.0}, info)};
}

BodyId World::add_piston(const PistonDef& d) {
  require(d.mass > 0, "piston mass must be > 0");
  validate(d.material);
  BodyInfo info;
  info.kind = BodyKind::piston;
  info.mass = d.mass;
  info.normal = {0.0, -1.0};
  info.material = d.material;
  info.feels_gravity = d.feels_gravity;
  const auto index = bodies_.add({}, {}, {{0.0, d.y}, 0.0}, info);
  const BodyId id{index};
  if (d.drive == PistonDrive::force) {
    set_piston_force(id, d.force);
  } else {
    set_piston_velocity(id, d.velocity);
  }
  return id;
}

void World::set_external_force(BodyId b, Vec2 force, double torque) {
  bodies_.info[b.index].force = force;
  bodies_.info[b.index].torque = torque;
}

void World::set_piston_force(BodyId p, double force) {
  BodyInfo& info = bodies_.info[p.index];
  require(info.kind == BodyKind::piston, "not a piston");
  info.drive = PistonDrive::force;
  info.force = {0.0, -force};
  bodies_.mass[p.index].inv_mass = {0.0, 1.0 / info.mass};
}

void World::set_piston_velocity(BodyId p, double velocity_y) {
  BodyInfo& info = bodies_.info[p.index];
  require(info.kind == BodyKind::piston, "not a piston");
  info.drive = PistonDrive::velocity;
  info.force = {};
  info.feels_gravity = false;
  bodies_.mass[p.index].inv_mass = {};  // infinite mass: contacts cannot change its velocity
  bodies_.velocity[p.index].v = {0.0, velocity_y};
}

void World::set_velocity(BodyId b, Vec2 v, double w) {
  bodies_.velocity[b.index] = {v, w};
}

void World::find_contacts(double alert) {
  search_.find(bodies_, {alert, settings_.periodic_x, settings_.period_x}, candidates_);
}

void World::find_contacts_per_pair(double alert) {
  alert_extensions(bodies_, settings_, 0.25 * alert, free_velocity_, extension_);
  search_.find(bodies_,
               {alert, settings_.periodic_x, settings_.period_x, settings_.time_step, extension_},
               candidates_);
}

NeckEvents World::update_contacts() {
  return contacts_.update(candidates_, bodies_, settings_);
}

void World::find_closing_pairs() {
  contacts_.find_closing_pairs(search_, bodies_, free_velocity_, extension_, settings_, added_);
}

void World::insert_added() {
  contacts_.insert(added_, bodies_, settings_);
}

void World::move_bodies() {
  integrate_positions(bodies_, settings_);
}

void World::warm_start() {
  contacts_.warm_start(bodies_, settings_.time_step, settings_.solver.warm_start);
}

void World::store_forces() {
  contacts_.store_forces(settings_.time_step);
}

std::vector<ContactView> World::contacts() const {
  std::vector<ContactView> out;
  out.reserve(contacts_.size());
  const auto rows = contacts_.rows();
  const auto info = contacts_.info();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ContactRow& r = rows[k];
    const ContactInfo& c = info[k];
    ContactView v;
    v.a = {r.i};
    v.b = {r.j};
    v.normal = r.n;
    // Midway across the gap, measured from body a's centre (in a's periodic frame); for a wall
    // contact from the disk. Positions are those after the step, the frame that of the step.
    if (bodies_.is_disk(r.i)) {
      v.point = bodies_.pose[r.i].x + (r.ri + 0.5 * c.gap) * r.n;
    } else {
      v.point = bodies_.pose[r.j].x - (r.rj + 0.5 * c.gap) * r.n;
    }
    v.gap = c.gap;
    v.force_n = r.pn / settings_.time_step;
    v.force_t = r.pt / settings_.time_step;
    v.torque_r = r.pr / settings_.time_step;
    v.state = r.state;
    v.neck = c.neck;
    out.push_back(v);
  }
  return out;
}

Vec2 World::contact_force_on(BodyId b) const {
  Vec2 f{};
  const auto rows = contacts_.rows();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double dt = settings_.time_step;
    const Vec2 fj = (rows[k].pn / dt) * rows[k].n + (rows[k].pt / dt) * perp(rows[k].n);
    if (rows[k].j == b.index) f += fj;
    if (rows[k].i == b.index) f -= fj;
  }
  return f;
}

}  // namespace compacta
