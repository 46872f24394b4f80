#include "contact_set.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace compacta {

const Material& pair_material(const Bodies& bodies, std::uint32_t i, std::uint32_t j,
                              const WorldSettings& settings) {
  if (!bodies.is_disk(i)) return bodies.info[i].material;
  if (!bodies.is_disk(j)) return bodies.info[j].material;
  return settings.particle_material;
}

namespace {

// Frame, gap and Delassus block of a candidate pair at the start of the step (PHYSICS.md §3).
void build_row(const CandidatePair& c, const Bodies& bodies, double period_x, ContactRow& row,
               ContactInfo& info) {
  const std::uint32_t i = c.i;
  const std::uint32_t j = c.j;
  const BodyMass& mi = bodies.mass[i];
  const BodyMass& mj = bodies.mass[j];
  row.i = i;
  row.j = j;
  if (bodies.is_disk(i)) {
    Vec2 d = bodies.pose[j].x - bodies.pose[i].x;
    d.x += c.image * period_x;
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

// The law's part of a row, once its neck is known.
void finish_row(const Material& m, bool neck, double dt, ContactRow& row, ContactInfo& info) {
  info.neck = neck;
  row.un_target = -info.gap / dt;
  row.cohesion_impulse = neck ? m.cohesion_force * dt : 0.0;
  row.mu = m.friction;
  const double arm = m.rolling_friction * rolling_radius(row);
  row.roll_arm = m.rolling_law == RollingLaw::neck ? -arm : arm;
}

// The dimension's half of a row for the shared bookkeeping (contact_rows.hpp): its frame, its
// material and its law.
struct RowMaker {
  const Bodies& bodies;
  const WorldSettings& settings;
  double period_x;
  void operator()(const CandidatePair& c, ContactRow& row, ContactInfo& info) const {
    build_row(c, bodies, period_x, row, info);
  }
  const Material& operator()(const CandidatePair& c) const {
    return pair_material(bodies, c.i, c.j, settings);
  }
  void operator()(const Material& m, bool neck, ContactRow& row, ContactInfo& info) const {
    finish_row(m, neck, settings.time_step, row, info);
  }
};

}  // namespace

NeckEvents ContactSet::update(std::span<const CandidatePair> candidates, const Bodies& bodies,
                              const WorldSettings& settings) {
  const RowMaker make{bodies, settings, settings.periodic_x ? settings.period_x : 0.0};
  return merge_candidates(
      rows_, info_, candidates, settings.neck_formation,
      [](const ContactRow& old, ContactRow& row) {
        row.state = old.state;
        row.pn = old.pn;
        row.pt = old.pt;
        row.pr = old.pr;
      },
      make, make, make);
}

void ContactSet::insert(std::span<const CandidatePair> added, const Bodies& bodies,
                        const WorldSettings& settings) {
  const RowMaker make{bodies, settings, settings.periodic_x ? settings.period_x : 0.0};
  insert_pairs(rows_, info_, added, make, make, make);
}

void ContactSet::gather_near(std::span<const CandidatePair> pairs, const Bodies& bodies,
                             NearRows& near) const {
  gather_near_rows(
      rows(), pairs, bodies.size(),
      [&bodies](std::uint32_t b) {
        const BodyMass& m = bodies.mass[b];
        return m.inv_mass.x != 0.0 || m.inv_mass.y != 0.0 || m.inv_inertia != 0.0;
      },
      near);
}

void ContactSet::scatter_near(const NearRows& near) {
  for (std::size_t q = 0; q < near.index.size(); ++q) rows_[near.index[q]] = near.rows[q];
}

void ContactSet::find_closing_pairs(const NeighbourSearch& search, const Bodies& bodies,
                                    std::span<const Vec2> free_velocity,
                                    std::span<const double> extension,
                                    const WorldSettings& settings,
                                    std::vector<CandidatePair>& out) const {
  out.clear();
  const double dt = settings.time_step;
  const double period_x = settings.periodic_x ? settings.period_x : 0.0;
  // Bodies whose velocity changed by more than the alert allowed for, and the fastest speed.
  double v_max = 0.0;
  bool any = false;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const Vec2 v = bodies.velocity[b].v;
    v_max = std::max(v_max, length(v));
    any = any || dt * length(v - free_velocity[b]) > extension[b];
  }
  if (!any) return;
  std::vector<std::uint32_t> walls;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    if (!bodies.is_disk(b)) walls.push_back(b);
  }
  double r_max = 0.0;
  for (const auto d : bodies.disks) r_max = std::max(r_max, bodies.mass[d].radius);
  const auto has_row = [&](std::uint32_t i, std::uint32_t j) {
    const auto it =
        std::lower_bound(rows_.begin(), rows_.end(), std::pair{i, j},
                         [](const ContactRow& r, std::pair<std::uint32_t, std::uint32_t> p) {
                           return before(r.i, r.j, p.first, p.second);
                         });
    return it != rows_.end() && it->i == i && it->j == j;
  };
  // Predicted gap (M2) at twice the approach speed: h + 2 Δt min(0, u_n') < 0. Tested before
  // the row lookup (a binary search over the rows): most pairs within the search radius do
  // not close; in a collapsing pile this took stage 5b from 31 to 8 ms per step
  // (docs/performance.md, "The parallel sweep").
  const auto closes = [&](double gap, double un) {
    return gap + 2.0 * dt * std::min(0.0, un) < 0.0;
  };
  const auto test_disks = [&](std::uint32_t i, std::uint32_t j) {
    Vec2 d = bodies.pose[j].x - bodies.pose[i].x;
    std::int32_t image = 0;
    if (settings.periodic_x) {
      const double shift = -period_x * std::round(d.x / period_x);
      image = shift == 0.0 ? 0 : (shift > 0.0 ? 1 : -1);
      d.x += image * period_x;
    }
    const double dist = length(d);
    if (!(dist > 0.0)) return;
    const Vec2 n = d * (1.0 / dist);
    const double gap = dist - bodies.mass[i].radius - bodies.mass[j].radius;
    const double un = dot(bodies.velocity[j].v - bodies.velocity[i].v, n);
    if (closes(gap, un) && !has_row(i, j)) out.push_back({i, j, image});
  };
  const auto test_wall = [&](std::uint32_t w, std::uint32_t d) {
    const Vec2 n = bodies.info[w].normal;
    const double gap = dot(bodies.pose[d].x - bodies.pose[w].x, n) - bodies.mass[d].radius;
    const double un = dot(bodies.velocity[d].v - bodies.velocity[w].v, n);
    if (closes(gap, un) && !has_row(w, d)) out.push_back({w, d, 0});
  };
  for (std::uint32_t a = 0; a < bodies.size(); ++a) {
    const Vec2 va = bodies.velocity[a].v;
    if (!(dt * length(va - free_velocity[a]) > extension[a])) continue;
    if (!bodies.is_disk(a)) {
      for (const auto d : bodies.disks) test_wall(a, d);
      continue;
    }
    // A pair closes only if its gap is below Δt |v_b − v_a| ≤ Δt (|v_a| + v_max).
    const double radius = bodies.mass[a].radius + r_max + 2.0 * dt * (length(va) + v_max);
    search.for_each_near(bodies.pose[a].x, radius, [&](std::uint32_t b) {
      if (b != a) test_disks(std::min(a, b), std::max(a, b));
    });
    for (const auto w : walls) test_wall(w, a);
  }
  std::sort(out.begin(), out.end(), [](const CandidatePair& x, const CandidatePair& y) {
    return before(x.i, x.j, y.i, y.j);
  });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const CandidatePair& x, const CandidatePair& y) {
                          return x.i == y.i && x.j == y.j;
                        }),
            out.end());
}

void ContactSet::warm_start(Bodies& bodies, double /*dt*/, bool enabled) {
  if (!enabled) {
    for (ContactRow& c : rows_) c.pn = c.pt = c.pr = 0.0;
    return;
  }
  for (const ContactRow& c : rows_) {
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

void ContactSet::store_forces(double /*dt*/) {}

std::uint64_t ContactSet::form_necks_on_contact(const Bodies& bodies,
                                                const WorldSettings& settings) {
  return form_necks_where(rows(), info_, [&](std::size_t k) {
    return rows_[k].state & kClosed && rows_[k].pn > 0.0 &&
           cohesive(pair_material(bodies, rows_[k].i, rows_[k].j, settings));
  });
}

std::uint64_t ContactSet::form_necks_within(double max_gap, const Bodies& bodies,
                                            const WorldSettings& settings) {
  return form_necks_where(rows(), info_, [&](std::size_t k) {
    return info_[k].gap < max_gap &&
           cohesive(pair_material(bodies, rows_[k].i, rows_[k].j, settings));
  });
}

}  // namespace compacta
