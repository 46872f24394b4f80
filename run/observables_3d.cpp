// Observables of a 3D compaction state (issue 14; PHYSICS.md §7 in 3D). Formulas and
// conventions: observables_3d.hpp and docs/observables.md ("3D").
#include "observables_3d.hpp"

#include <numbers>
#include <stdexcept>

#include "observables.hpp"

namespace compacta {

namespace {

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

// L_x L_z [length²]: the horizontal area of the box.
double box_area(const World3& world) {
  const Periodicity3& p = world.box();
  require(p.x && p.z, "a 3D compaction box is periodic in x and z");
  return p.period_x * p.period_z;
}

double at(Vec3 v, int c) {
  return c == 0 ? v.x : c == 1 ? v.y : v.z;
}

// t += s a ⊗ b.
void add_outer(Tensor3& t, double s, Vec3 a, Vec3 b) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.s[i][j] += s * at(a, i) * at(b, j);
  }
}

void scale(Tensor3& t, double s) {
  for (auto& row : t.s) {
    for (double& v : row) v *= s;
  }
}

// Σ ½ m v² + ½ I ω² over the spheres [force·length]; with only_touching the spin of a sphere
// without a closed contact or a neck is left out (packing_kinetic_energy).
double sphere_kinetic_energy(const World3& world, const CompactionBox3& box, bool only_touching) {
  std::vector<char> touching(world.body_count(), 1);
  if (only_touching) {
    touching.assign(world.body_count(), 0);
    for (const ContactView3& c : world.contacts()) {
      if (!c.neck && (c.state & kClosed) == 0) continue;
      touching[c.a.index] = 1;
      touching[c.b.index] = 1;
    }
  }
  double e = 0.0;
  for (const BodyId s : box.spheres) {
    const Vec3 v = world.velocity(s);
    e += 0.5 * world.mass(s) * dot(v, v);
    if (touching[s.index]) {
      const Vec3 w = world.angular_velocity(s);
      e += 0.5 * world.inertia(s) * dot(w, w);
    }
  }
  return e;
}

}  // namespace

double box_height(const World3& world, const CompactionBox3& box) {
  return world.position(box.piston).y - world.position(box.floor).y;
}

double box_volume(const World3& world, const CompactionBox3& box) {
  return box_area(world) * box_height(world, box);
}

double solid_fraction(const World3& world, const CompactionBox3& box) {
  double v = 0.0;
  for (const BodyId s : box.spheres) {
    const double r = world.radius(s);
    v += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  return v / box_volume(world, box);
}

Tensor3 StressTensor3::total() const {
  Tensor3 t = contact;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) t.s[i][j] += kinetic.s[i][j];
  }
  return t;
}

StressTensor3 stress_tensor(const World3& world, const CompactionBox3& box) {
  StressTensor3 s;
  // Love formula: ℓ ⊗ f per contact, ℓ = (r_a + r_b + h) n (a plane's radius is 0, so a plane
  // contact gives (r_b + h) n), f = R_n n + R_t on b.
  for (const ContactView3& c : world.contacts()) {
    const double arm = world.radius(c.a) + world.radius(c.b) + c.gap;
    add_outer(s.contact, arm, c.normal, c.force_n * c.normal + c.force_t);
  }
  for (const BodyId b : box.spheres) {
    const Vec3 v = world.velocity(b);
    add_outer(s.kinetic, world.mass(b), v, v);
  }
  const double inv_v = 1.0 / box_volume(world, box);
  scale(s.contact, inv_v);
  scale(s.kinetic, inv_v);
  return s;
}

double piston_contact_stress(const World3& world, const CompactionBox3& box) {
  // The particles push the piston up: the force on it has a positive y component.
  return world.contact_force_on(box.piston).y / box_area(world);
}

double packing_kinetic_energy(const World3& world, const CompactionBox3& box) {
  return sphere_kinetic_energy(world, box, true);
}

Coordination3 coordination(const World3& world, const CompactionBox3& box) {
  // The 2D count and rattler removal (observables.hpp) only read the bodies, the state, the neck
  // and R_n of a contact: the same algorithm with the 3D threshold d + 1 = 4.
  std::vector<ContactView> flat;
  for (const ContactView3& c : world.contacts()) {
    ContactView v;
    v.a = c.a;
    v.b = c.b;
    v.force_n = c.force_n;
    v.state = c.state;
    v.neck = c.neck;
    flat.push_back(v);
  }
  const Coordination z =
      coordination(flat, box.spheres, world.body_count(), CoordinationSettings{.min_contacts = 4});
  return {z.all.z(), z.non_rattler.z()};
}

Measurement3 measure(const World3& world, const CompactionBox3& box, double nu_max) {
  Measurement3 m;
  m.time = world.time();
  m.piston_y = world.position(box.piston).y;
  m.piston_vy = world.velocity(box.piston).y;
  m.nu = solid_fraction(world, box);
  m.volume_excess = nu_max > 0.0 ? volume_excess(m.nu, nu_max) : -1.0;
  m.sigma = stress_tensor(world, box).total();
  m.sigma_piston = piston_contact_stress(world, box);
  const Coordination3 z = coordination(world, box);
  m.z = z.z;
  m.z_no_rattlers = z.z_no_rattlers;
  for (const ContactView3& c : world.contacts()) {
    const bool pair = world.bodies().is_sphere(c.a.index) && world.bodies().is_sphere(c.b.index);
    m.necks += pair && c.neck ? 1 : 0;
  }
  m.contacts = world.last_step().contacts;
  m.closed = world.last_step().closed;
  m.kinetic_energy = sphere_kinetic_energy(world, box, false);
  return m;
}

}  // namespace compacta
