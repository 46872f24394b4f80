#include "contact_set.hpp"

#include <cmath>

namespace compacta {

const Material& pair_material(const Bodies& bodies, std::uint32_t i, std::uint32_t j,
                              const WorldSettings& settings) {
  if (!bodies.is_disk(i)) return bodies.info[i].material;
  if (!bodies.is_disk(j)) return bodies.info[j].material;
  return settings.particle_material;
}

namespace {

bool cohesive(const Material& m) {
  return m.cohesion_force > 0.0;
}

// Frame, gap and Delassus block of a candidate pair at the start of the step (PHYSICS.md §3).
void build_row(const CandidatePair& c, const Bodies& bodies, ContactRow& row, ContactInfo& info) {
  const std::uint32_t i = c.i;
  const std::uint32_t j = c.j;
  const BodyMass& mi = bodies.mass[i];
  const BodyMass& mj = bodies.mass[j];
  row.i = i;
  row.j = j;
  if (bodies.is_disk(i)) {
    Vec2 d = bodies.pose[j].x - bodies.pose[i].x;
    d.x += c.shift_x;
    const double dist = length(d);
    row.n = d * (1.0 / dist);
    info.gap = dist - mi.radius - mj.radius;
    row.ri = mi.radius;
  } else {
    row.n = bodies.info[i].normal;
    info.gap = dot(bodies.pose[j].x - bodies.pose[i].x, row.n) - mj.radius;
    row.ri = 0.0;
  }
  row.rj = mj.radius;
  info.shift_x = c.shift_x;
  const Vec2 n = row.n;
  const Vec2 t = perp(n);
  row.w_nn = dot(n, hadamard(mi.inv_mass, n)) + dot(n, hadamard(mj.inv_mass, n));
  row.w_tt = dot(t, hadamard(mi.inv_mass, t)) + dot(t, hadamard(mj.inv_mass, t)) +
             row.ri * row.ri * mi.inv_inertia + row.rj * row.rj * mj.inv_inertia;
  row.w_rr = mi.inv_inertia + mj.inv_inertia;
  row.w_tr = row.ri * mi.inv_inertia - row.rj * mj.inv_inertia;
}

// r̄ = 2 r_i r_j/(r_i + r_j) for two disks (PHYSICS.md §4); r_j for a disk on a wall [choice],
// so that a disk on an incline rests up to tan θ = μ_r, the classical rolling-resistance limit.
double rolling_radius(const ContactRow& row) {
  return row.ri > 0.0 ? 2.0 * row.ri * row.rj / (row.ri + row.rj) : row.rj;
}

}  // namespace

NeckEvents ContactSet::update(std::span<const CandidatePair> candidates, const Bodies& bodies,
                              const WorldSettings& settings) {
  old_rows_.swap(rows_);
  old_info_.swap(info_);
  rows_.resize(candidates.size());
  info_.resize(candidates.size());
  const double dt = settings.time_step;
  NeckEvents events;
  std::size_t o = 0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    const CandidatePair& c = candidates[k];
    ContactRow& row = rows_[k];
    ContactInfo& info = info_[k];
    row = ContactRow{};
    info = ContactInfo{};
    // Both lists are sorted by (i, j): advance through the old one, dropping pairs that left.
    while (o < old_rows_.size() &&
           (old_rows_[o].i < c.i || (old_rows_[o].i == c.i && old_rows_[o].j < c.j))) {
      if (old_info_[o].neck) ++events.broken;
      ++o;
    }
    const bool persists = o < old_rows_.size() && old_rows_[o].i == c.i && old_rows_[o].j == c.j;
    build_row(c, bodies, row, info);
    const Material& m = pair_material(bodies, c.i, c.j, settings);
    const bool in_range = info.gap < m.cohesion_range;
    bool neck = false;
    if (cohesive(m)) {
      if (settings.neck_formation == NeckFormation::within_range) {
        neck = in_range;
      } else {
        neck = persists && old_info_[o].neck && in_range;
      }
    }
    if (persists) {
      const ContactInfo& old = old_info_[o];
      if (old.neck && !neck) ++events.broken;
      if (!old.neck && neck) ++events.formed;
      row.state = old_rows_[o].state;
      info.force_n = old.force_n;
      info.force_t = old.force_t;
      info.torque_r = old.torque_r;
      ++o;
    } else if (neck) {
      ++events.formed;
    }
    info.neck = neck;
    row.un_target = -info.gap / dt;
    row.cohesion_impulse = neck ? m.cohesion_force * dt : 0.0;
    row.mu = m.friction;
    row.roll_arm = m.rolling_friction * rolling_radius(row);
  }
  for (; o < old_rows_.size(); ++o) {
    if (old_info_[o].neck) ++events.broken;
  }
  return events;
}

void ContactSet::warm_start(Bodies& bodies, double dt, bool enabled) {
  if (!enabled) return;
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    ContactRow& c = rows_[k];
    const ContactInfo& info = info_[k];
    c.pn = info.force_n * dt;
    c.pt = info.force_t * dt;
    c.pr = info.torque_r * dt;
    const Vec2 p = c.pn * c.n + c.pt * perp(c.n);
    const BodyMass& mi = bodies.mass[c.i];
    const BodyMass& mj = bodies.mass[c.j];
    BodyVelocity& bi = bodies.velocity[c.i];
    BodyVelocity& bj = bodies.velocity[c.j];
    bj.v += hadamard(mj.inv_mass, p);
    bj.w += mj.inv_inertia * (c.pr - c.rj * c.pt);
    bi.v -= hadamard(mi.inv_mass, p);
    bi.w -= mi.inv_inertia * (c.pr + c.ri * c.pt);
  }
}

void ContactSet::store_forces(double dt) {
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    info_[k].force_n = rows_[k].pn / dt;
    info_[k].force_t = rows_[k].pt / dt;
    info_[k].torque_r = rows_[k].pr / dt;
  }
}

std::uint64_t ContactSet::form_necks_on_contact(const Bodies& bodies,
                                                const WorldSettings& settings) {
  std::uint64_t formed = 0;
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    if (info_[k].neck || !(rows_[k].state & kClosed) || rows_[k].pn <= 0.0) continue;
    if (!cohesive(pair_material(bodies, rows_[k].i, rows_[k].j, settings))) continue;
    info_[k].neck = true;
    ++formed;
  }
  return formed;
}

std::uint64_t ContactSet::form_necks_within(double max_gap, const Bodies& bodies,
                                            const WorldSettings& settings) {
  std::uint64_t formed = 0;
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    if (info_[k].neck || info_[k].gap >= max_gap) continue;
    if (!cohesive(pair_material(bodies, rows_[k].i, rows_[k].j, settings))) continue;
    info_[k].neck = true;
    ++formed;
  }
  return formed;
}

}  // namespace compacta
