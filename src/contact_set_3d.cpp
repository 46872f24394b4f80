#include "contact_set_3d.hpp"

#include <algorithm>
#include <cmath>

#include "solver_row_3d.hpp"

namespace compacta {

const Material& pair_material(const Bodies3& bodies, std::uint32_t i, std::uint32_t j,
                              const WorldSettings& settings) {
  if (!bodies.is_sphere(i)) return bodies.info[i].material;
  if (!bodies.is_sphere(j)) return bodies.info[j].material;
  return settings.particle_material;
}

namespace {

// The inverse mass in the tangent plane: spheres are isotropic; a plane has none, and the piston
// moves along its normal ŷ only, so it has none in its tangent plane either.
double tangential_inverse_mass(const BodyMass3& m) {
  return m.inv_mass.x;
}

// Frame, gap and Delassus block of a candidate pair at the start of the step (PHYSICS.md §3).
void build_row(const CandidatePair3& c, const Bodies3& bodies, const Periodicity3& box,
               ContactRow3& row, ContactInfo& info) {
  const BodyMass3& mi = bodies.mass[c.i];
  const BodyMass3& mj = bodies.mass[c.j];
  row.i = c.i;
  row.j = c.j;
  if (bodies.is_sphere(c.i)) {
    const Vec3 d = bodies.pose[c.j].x + image_shift(c, box) - bodies.pose[c.i].x;
    const double dist = norm(d);
    row.n = (1.0 / dist) * d;
    info.gap = dist - mi.radius - mj.radius;
    row.ri = mi.radius;
  } else {
    row.n = bodies.info[c.i].normal;
    info.gap = dot(bodies.pose[c.j].x - bodies.pose[c.i].x, row.n) - mj.radius;
    row.ri = 0.0;
  }
  row.rj = mj.radius;
  row.w = delassus_3d(tangential_inverse_mass(mi), mi.inv_inertia, row.ri,
                      tangential_inverse_mass(mj), mj.inv_inertia, row.rj);
  row.w.w_nn = dot(row.n, hadamard(mi.inv_mass, row.n)) + dot(row.n, hadamard(mj.inv_mass, row.n));
  // The impulses a persisting pair keeps (warm start) lay in last step's tangent plane: their
  // parts in this step's (in 2D the scalar P_t turns with the frame by itself).
  row.pt = tangential_part(row.pt, row.n);
  row.pr = tangential_part(row.pr, row.n);
}

// r̄ = 2 r_i r_j/(r_i + r_j) for two spheres, r_j for a sphere on a plane (as in 2D).
double rolling_radius(const ContactRow3& row) {
  return row.ri > 0.0 ? 2.0 * row.ri * row.rj / (row.ri + row.rj) : row.rj;
}

void finish_row(const Material& m, bool neck, double dt, ContactRow3& row, ContactInfo& info) {
  info.neck = neck;
  row.un_target = -info.gap / dt;
  row.cohesion_impulse = neck ? m.cohesion_force * dt : 0.0;
  row.mu = m.friction;
  const double sign = m.rolling_law == RollingLaw::neck ? -1.0 : 1.0;
  row.roll_arm = sign * m.rolling_friction * rolling_radius(row);
  row.torsion_arm = sign * m.torsion_friction * rolling_radius(row);
}

// The dimension's half of a row for the shared bookkeeping (contact_rows.hpp): its frame, its
// material and its law.
struct RowMaker {
  const Bodies3& bodies;
  const WorldSettings& settings;
  const Periodicity3& box;
  void operator()(const CandidatePair3& c, ContactRow3& row, ContactInfo& info) const {
    build_row(c, bodies, box, row, info);
  }
  const Material& operator()(const CandidatePair3& c) const {
    return pair_material(bodies, c.i, c.j, settings);
  }
  void operator()(const Material& m, bool neck, ContactRow3& row, ContactInfo& info) const {
    finish_row(m, neck, settings.time_step, row, info);
  }
};

}  // namespace

NeckEvents ContactSet3::update(std::span<const CandidatePair3> candidates, const Bodies3& bodies,
                               const WorldSettings& settings, const Periodicity3& box) {
  const RowMaker make{bodies, settings, box};
  return merge_candidates(
      rows_, info_, candidates, settings.neck_formation,
      [](const ContactRow3& old, ContactRow3& row) {
        row.state = old.state;
        row.pn = old.pn;
        row.pt = old.pt;
        row.pr = old.pr;
        row.po = old.po;
      },
      make, make, make);
}

void ContactSet3::insert(std::span<const CandidatePair3> added, const Bodies3& bodies,
                         const WorldSettings& settings, const Periodicity3& box) {
  const RowMaker make{bodies, settings, box};
  insert_pairs(rows_, info_, added, make, make, make);
}

void ContactSet3::gather_near(std::span<const CandidatePair3> pairs, const Bodies3& bodies,
                              NearRows3& near) const {
  gather_near_rows(
      rows(), pairs, bodies.size(),
      [&bodies](std::uint32_t b) {
        const BodyMass3& m = bodies.mass[b];
        return m.inv_mass != Vec3{} || m.inv_inertia != 0.0;
      },
      near);
}

void ContactSet3::scatter_near(const NearRows3& near) {
  for (std::size_t q = 0; q < near.index.size(); ++q) rows_[near.index[q]] = near.rows[q];
}

void ContactSet3::warm_start(Bodies3& bodies, bool enabled) {
  if (!enabled) {
    for (ContactRow3& c : rows_) {
      c.pn = c.po = 0.0;
      c.pt = c.pr = Vec3{};
    }
    return;
  }
  for (const ContactRow3& c : rows_) {
    SolverRow3 frame;
    frame.n = c.n;
    apply_impulse<true>(frame, bodies.velocity[c.i], bodies.velocity[c.j], bodies.mass[c.i],
                        bodies.mass[c.j], LocalSolution3{c.pn, c.pt, c.pr, c.po, kOpen});
  }
}

std::uint64_t ContactSet3::form_necks_on_contact(const Bodies3& bodies,
                                                 const WorldSettings& settings) {
  return form_necks_where(rows(), info_, [&](std::size_t k) {
    return rows_[k].state & kClosed && rows_[k].pn > 0.0 &&
           cohesive(pair_material(bodies, rows_[k].i, rows_[k].j, settings));
  });
}

std::uint64_t ContactSet3::form_necks_within(double max_gap, const Bodies3& bodies,
                                             const WorldSettings& settings) {
  return form_necks_where(rows(), info_, [&](std::size_t k) {
    return info_[k].gap < max_gap &&
           cohesive(pair_material(bodies, rows_[k].i, rows_[k].j, settings));
  });
}

void ContactSet3::find_closing_pairs(const NeighbourSearch3& search, const Bodies3& bodies,
                                     std::span<const Vec3> free_velocity,
                                     std::span<const double> extension,
                                     const WorldSettings& settings, const Periodicity3& box,
                                     std::vector<CandidatePair3>& out) const {
  out.clear();
  const double dt = settings.time_step;
  // Bodies whose velocity changed by more than the alert allowed for, and the fastest speed.
  double v_max = 0.0;
  bool any = false;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    const Vec3 v = bodies.velocity[b].v;
    v_max = std::max(v_max, norm(v));
    any = any || dt * norm(v - free_velocity[b]) > extension[b];
  }
  if (!any) return;
  std::vector<std::uint32_t> planes;
  for (std::uint32_t b = 0; b < bodies.size(); ++b) {
    if (!bodies.is_sphere(b)) planes.push_back(b);
  }
  double r_max = 0.0;
  for (const auto s : bodies.spheres) r_max = std::max(r_max, bodies.mass[s].radius);
  const auto has_row = [&](std::uint32_t i, std::uint32_t j) {
    const auto it =
        std::lower_bound(rows_.begin(), rows_.end(), std::pair{i, j},
                         [](const ContactRow3& r, std::pair<std::uint32_t, std::uint32_t> p) {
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
  const auto image = [](double d, bool periodic, double period) -> std::int16_t {
    if (!periodic) return 0;
    const double shift = -period * std::round(d / period);
    return shift == 0.0 ? 0 : (shift > 0.0 ? 1 : -1);
  };
  const auto test_spheres = [&](std::uint32_t i, std::uint32_t j) {
    const Vec3 raw = bodies.pose[j].x - bodies.pose[i].x;
    CandidatePair3 c{i, j, image(raw.x, box.x, box.period_x), image(raw.z, box.z, box.period_z)};
    const Vec3 d = raw + image_shift(c, box);
    const double dist = norm(d);
    if (!(dist > 0.0)) return;
    const Vec3 n = (1.0 / dist) * d;
    const double gap = dist - bodies.mass[i].radius - bodies.mass[j].radius;
    const double un = dot(bodies.velocity[j].v - bodies.velocity[i].v, n);
    if (closes(gap, un) && !has_row(i, j)) out.push_back(c);
  };
  const auto test_plane = [&](std::uint32_t p, std::uint32_t s) {
    const Vec3 n = bodies.info[p].normal;
    const double gap = dot(bodies.pose[s].x - bodies.pose[p].x, n) - bodies.mass[s].radius;
    const double un = dot(bodies.velocity[s].v - bodies.velocity[p].v, n);
    if (closes(gap, un) && !has_row(p, s)) out.push_back({p, s, 0, 0});
  };
  for (std::uint32_t a = 0; a < bodies.size(); ++a) {
    const Vec3 va = bodies.velocity[a].v;
    if (!(dt * norm(va - free_velocity[a]) > extension[a])) continue;
    if (!bodies.is_sphere(a)) {
      for (const auto s : bodies.spheres) test_plane(a, s);
      continue;
    }
    // A pair closes only if its gap is below Δt |v_b − v_a| ≤ Δt (|v_a| + v_max).
    const double radius = bodies.mass[a].radius + r_max + 2.0 * dt * (norm(va) + v_max);
    search.for_each_near(bodies.pose[a].x, radius, [&](std::uint32_t b) {
      if (b != a) test_spheres(std::min(a, b), std::max(a, b));
    });
    for (const auto p : planes) test_plane(p, a);
  }
  std::sort(out.begin(), out.end(), [](const CandidatePair3& x, const CandidatePair3& y) {
    return before(x.i, x.j, y.i, y.j);
  });
  out.erase(std::unique(out.begin(), out.end(),
                        [](const CandidatePair3& x, const CandidatePair3& y) {
                          return x.i == y.i && x.j == y.j;
                        }),
            out.end());
}

}  // namespace compacta
