#include "measure.hpp"

#include "observables.hpp"

namespace compacta {

Measurement measure(const World& world, const scenes::CompactionBox& box, double nu_max) {
  Measurement m;
  m.time = world.time();
  m.piston_y = world.position(box.piston).y;
  m.piston_vy = world.velocity(box.piston).y;
  m.nu = solid_fraction(world, box);
  m.volume_excess = nu_max > 0.0 ? volume_excess(m.nu, nu_max) : -1.0;
  const StressTensor sigma = stress_tensor(world, box);
  const Tensor2 total = sigma.total();
  m.sigma_xx = total.xx;
  m.sigma_yy = total.yy;
  m.sigma_xy = total.xy;
  m.sigma_kinetic_yy = sigma.kinetic.yy;
  m.sigma_piston = piston_contact_stress(world, box);
  const Coordination z = coordination(world, box);
  m.z = z.all.z();
  m.z_no_rattlers = z.non_rattler.z();
  m.necks = static_cast<std::uint32_t>(z.necks);
  m.contacts = world.last_step().contacts;
  m.closed = world.last_step().closed;
  m.kinetic_energy = kinetic_energy(world, box).disks();
  return m;
}

}  // namespace compacta
