// Observables of a compaction state (PHYSICS.md §7). Formulas and conventions: observables.hpp
// and docs/observables.md.
#include "observables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace compacta {

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

double period_x(const World& world) {
  require(world.settings().periodic_x, "a compaction box is periodic in x");
  return world.settings().period_x;
}

// ℓ ⊗ f of one contact: ℓ = (r_a + r_b + h) n, f = R_n n + R_t t on b (observables.hpp).
Tensor2 branch_times_force(const World& world, const ContactView& c) {
  const double arm = world.radius(c.a) + world.radius(c.b) + c.gap;
  const Vec2 l = arm * c.normal;
  const Vec2 f = c.force_n * c.normal + c.force_t * perp(c.normal);
  return {l.x * f.x, l.x * f.y, l.y * f.x, l.y * f.y};
}

}  // namespace

// ---- Volume and density ------------------------------------------------------------------------

double box_height(const World& world, const scenes::CompactionBox& box) {
  return world.position(box.piston).y - world.position(box.floor).y;
}

double box_volume(const World& world, const scenes::CompactionBox& box) {
  return period_x(world) * box_height(world, box);
}

double volume_excess(double solid_fraction, double solid_fraction_max) {
  return solid_fraction_max / solid_fraction - 1.0;
}

// ---- Stress ------------------------------------------------------------------------------------

Tensor2 operator+(const Tensor2& a, const Tensor2& b) {
  return {a.xx + b.xx, a.xy + b.xy, a.yx + b.yx, a.yy + b.yy};
}

Tensor2 operator*(double s, const Tensor2& a) {
  return {s * a.xx, s * a.xy, s * a.yx, s * a.yy};
}

StressTensor stress_tensor(const World& world, const scenes::CompactionBox& box) {
  StressTensor s;
  for (const ContactView& c : world.contacts()) {
    s.contact = s.contact + branch_times_force(world, c);
  }
  for (const BodyId d : box.disks) {
    const Vec2 v = world.velocity(d);
    const double m = world.mass(d);
    s.kinetic = s.kinetic + Tensor2{m * v.x * v.x, m * v.x * v.y, m * v.y * v.x, m * v.y * v.y};
  }
  const double inv_v = 1.0 / box_volume(world, box);
  s.contact = inv_v * s.contact;
  s.kinetic = inv_v * s.kinetic;
  return s;
}

double dimensionless_stress(double sigma, double radius, double cohesion_force) {
  return sigma * radius / cohesion_force;
}

Tensor2 dimensionless_stress(const Tensor2& sigma, double radius, double cohesion_force) {
  return (radius / cohesion_force) * sigma;
}

double piston_stress(const World& world, const scenes::CompactionBox& box) {
  const BodyInfo& info = world.bodies().info[box.piston.index];
  if (info.drive != PistonDrive::force) return 0.0;
  return -info.force.y / period_x(world);  // the drive force is (0, −F)
}

double piston_contact_stress(const World& world, const scenes::CompactionBox& box) {
  return world.contact_force_on(box.piston).y / period_x(world);
}

// ---- Coordination ------------------------------------------------------------------------------

bool is_active_contact(const ContactView& c) {
  return c.neck || ((c.state & kClosed) != 0 && c.force_n > 0.0);
}

double ContactCount::z() const {
  return disks > 0 ? 2.0 * pair_contacts / disks : 0.0;
}

double ContactCount::z_with_walls() const {
  return disks > 0 ? (2.0 * pair_contacts + wall_contacts) / disks : 0.0;
}

Coordination coordination(std::span<const ContactView> contacts, std::span<const BodyId> disks,
                          std::uint32_t body_count, const CoordinationSettings& settings) {
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  // Local index of each disk; every other body is a boundary.
  std::vector<std::uint32_t> local(body_count, kNone);
  for (std::uint32_t k = 0; k < disks.size(); ++k) local[disks[k].index] = k;
  const auto n = static_cast<std::uint32_t>(disks.size());

  Coordination out;
  out.all.disks = static_cast<int>(n);
  // Active contacts: per disk its contact count (walls included) and its disk neighbours (CSR).
  std::vector<int> count(n, 0);
  std::vector<std::uint32_t> first(n + 1, 0);
  struct Pair {
    std::uint32_t a, b;
  };
  std::vector<Pair> pairs;
  for (const ContactView& c : contacts) {
    require(c.a.index < body_count && c.b.index < body_count, "contact body out of range");
    const std::uint32_t a = local[c.a.index];
    const std::uint32_t b = local[c.b.index];
    if (a == kNone && b == kNone) continue;  // not a contact of the box's disks
    const bool pair = a != kNone && b != kNone;
    if (pair && c.neck) ++out.necks;
    if (!is_active_contact(c)) continue;
    if (pair) {
      ++out.all.pair_contacts;
      pairs.push_back({a, b});
      ++first[a + 1];
      ++first[b + 1];
      ++count[a];
      ++count[b];
    } else {
      ++out.all.wall_contacts;
      ++count[a != kNone ? a : b];
    }
  }
  for (std::uint32_t k = 0; k < n; ++k) first[k + 1] += first[k];
  std::vector<std::uint32_t> neighbour(first[n]);
  {
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (const Pair& p : pairs) {
      neighbour[fill[p.a]++] = p.b;
      neighbour[fill[p.b]++] = p.a;
    }
  }

  // Rattler removal: drop every disk with fewer than min_contacts contacts, with its contacts,
  // until none is left below the threshold.
  std::vector<bool> removed(n, false);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t k = 0; k < n; ++k) {
    if (count[k] < settings.min_contacts) {
      removed[k] = true;
      queue.push_back(k);
    }
  }
  while (!queue.empty()) {
    const std::uint32_t k = queue.back();
    queue.pop_back();
    for (std::uint32_t e = first[k]; e < first[k + 1]; ++e) {
      const std::uint32_t j = neighbour[e];
      if (removed[j]) continue;
      if (--count[j] < settings.min_contacts) {
        removed[j] = true;
        queue.push_back(j);
      }
    }
  }

  for (std::uint32_t k = 0; k < n; ++k) {
    if (removed[k]) continue;
    ++out.non_rattler.disks;
    int to_disks = 0;
    for (std::uint32_t e = first[k]; e < first[k + 1]; ++e)
      to_disks += removed[neighbour[e]] ? 0 : 1;
    out.non_rattler.pair_contacts += to_disks;  // each pair seen from both sides: halved below
    out.non_rattler.wall_contacts += count[k] - to_disks;
  }
  out.non_rattler.pair_contacts /= 2;
  return out;
}

Coordination coordination(const World& world, const scenes::CompactionBox& box,
                          const CoordinationSettings& settings) {
  const std::vector<ContactView> contacts = world.contacts();
  return coordination(contacts, box.disks, world.body_count(), settings);
}

// ---- Energy and momentum -----------------------------------------------------------------------

KineticEnergy kinetic_energy(const World& world, const scenes::CompactionBox& box) {
  KineticEnergy e;
  for (const BodyId d : box.disks) {
    const Vec2 v = world.velocity(d);
    const double w = world.angular_velocity(d);
    e.translational += 0.5 * world.mass(d) * dot(v, v);
    e.rotational += 0.5 * world.inertia(d) * w * w;
  }
  const double vp = world.velocity(box.piston).y;
  e.piston = 0.5 * world.mass(box.piston) * vp * vp;
  return e;
}

double packing_kinetic_energy(const World& world, const scenes::CompactionBox& box) {
  std::vector<char> touching(world.body_count(), 0);
  for (const ContactView& c : world.contacts()) {
    if (!c.neck && (c.state & kClosed) == 0) continue;
    touching[c.a.index] = 1;
    touching[c.b.index] = 1;
  }
  double e = 0.0;
  for (const BodyId d : box.disks) {
    const Vec2 v = world.velocity(d);
    e += 0.5 * world.mass(d) * dot(v, v);
    if (touching[d.index]) {
      const double w = world.angular_velocity(d);
      e += 0.5 * world.inertia(d) * w * w;
    }
  }
  return e;
}

Momentum momentum(const World& world, const scenes::CompactionBox& box) {
  Momentum p;
  for (const BodyId d : box.disks) p.disks += world.mass(d) * world.velocity(d);
  p.piston_y = world.mass(box.piston) * world.velocity(box.piston).y;
  return p;
}

// ---- Profiles along y --------------------------------------------------------------------------

double disk_area_below(double centre_y, double radius, double y) {
  const double u = std::clamp((y - centre_y) / radius, -1.0, 1.0);
  return radius * radius * (std::acos(-u) + u * std::sqrt(1.0 - u * u));
}

Profiles profiles(const World& world, const scenes::CompactionBox& box, int bins) {
  require(bins >= 1, "profiles need at least one bin");
  const double height = box_height(world, box);
  require(height > 0.0, "the piston must be above the floor");
  const double lx = period_x(world);
  const auto nb = static_cast<std::size_t>(bins);
  Profiles p;
  p.y_floor = world.position(box.floor).y;
  p.bin_width = height / bins;
  p.y.resize(nb);
  p.solid_fraction.assign(nb, 0.0);
  p.mass.assign(nb, 0.0);
  p.velocity_y.assign(nb, 0.0);
  std::vector<double> momentum_y(nb, 0.0);
  for (std::size_t k = 0; k < nb; ++k) {
    p.y[k] = p.y_floor + (static_cast<double>(k) + 0.5) * p.bin_width;
  }
  // Bin index of a height, clamped to the box.
  const auto bin_of = [&](double y) {
    const double k = std::floor((y - p.y_floor) / p.bin_width);
    return static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(bins - 1)));
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (const BodyId d : box.disks) {
    const double c = world.position(d).y;
    const double r = world.radius(d);
    const double density = world.mass(d) / (std::numbers::pi * r * r);
    const double vy = world.velocity(d).y;
    const std::size_t k0 = bin_of(c - r);
    const std::size_t k1 = bin_of(c + r);
    // The slices telescope: their areas add up to A(+∞) − A(−∞) = πr². The disk lies above the
    // lower edge of bin k0 and below the upper edge of bin k1 (or they are the box's ends), so
    // those two edges are taken at −∞ and +∞.
    double below = 0.0;  // A at the lower edge of bin k
    for (std::size_t k = k0; k <= k1; ++k) {
      const double top = k == k1 ? inf : p.y_floor + static_cast<double>(k + 1) * p.bin_width;
      const double above = disk_area_below(c, r, top);
      const double a = above - below;
      below = above;
      p.solid_fraction[k] += a;
      p.mass[k] += density * a;
      momentum_y[k] += density * a * vy;
    }
  }
  for (std::size_t k = 0; k < nb; ++k) {
    p.solid_fraction[k] /= lx * p.bin_width;
    if (p.mass[k] > 0.0) p.velocity_y[k] = momentum_y[k] / p.mass[k];
  }
  return p;
}

}  // namespace compacta
