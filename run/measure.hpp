// The quantities of one state that the outputs record (PHYSICS.md §7), gathered in one place so
// that series.csv, summary.json and levels.csv report the same numbers.
#pragma once

#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

struct Measurement {
  double time = 0.0;
  double piston_y = 0.0, piston_vy = 0.0;
  double nu = 0.0;              // solid fraction
  double volume_excess = -1.0;  // Ẽ = ν_max/ν − 1 (paper Eq. 2); −1 when ν_max is unknown
  double sigma_xx = 0.0, sigma_yy = 0.0, sigma_xy = 0.0;  // total stress [force/length]
  double sigma_kinetic_yy = 0.0;                          // kinetic part of σ_yy
  double sigma_piston = 0.0;  // force of the particles on the piston / L_x
  double z = 0.0;             // coordination number, disk–disk contacts
  double z_no_rattlers = 0.0;
  std::uint32_t contacts = 0;  // rows of the contact problem
  std::uint32_t closed = 0;    // closed contacts
  std::uint32_t necks = 0;     // pairs joined by a neck
  double kinetic_energy = 0.0;
};

// stress_scale = r/F_c turns a stress into σ̃.
Measurement measure(const World& world, const scenes::CompactionBox& box, double nu_max);

}  // namespace compacta
