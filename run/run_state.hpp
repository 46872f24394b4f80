// Everything of a run besides the World that later steps and outputs depend on. Trivially
// copyable: the checkpoint stores it as it is (checkpoint.hpp validates it on reading).
#pragma once

#include <cstdint>

#include "rest_rule.hpp"

namespace compacta {

struct RunState {
  std::uint64_t step = 0;
  std::int32_t level = 0;  // quasi-static level
  std::uint64_t level_start_step = 0;
  RestState rest;               // the rest rule's memory (rest_rule.hpp)
  double applied_stress = 0.0;  // σ on the piston now [force/length]
  double piston_work = 0.0;     // work of the piston on the particles
  double gravity_work = 0.0;    // work of gravity on the particles
  double initial_kinetic = 0.0;
  double initial_nu = 0.0;
  double initial_z = 0.0;
  std::uint32_t floor = 0, piston = 0;  // body indices
  double period_x = 0.0;                // L_x of the packing [length]
  std::int32_t vtk_frames = 0;
  std::uint64_t series_bytes = 0, profiles_bytes = 0, levels_bytes = 0;
  std::int32_t finished = 0;  // 1 at rest / target reached, 2 time limit
  double wall_seconds = 0.0;
  // The piston's own energy book (docs/formats.md, "Energy books"): the work of its drive
  // (F Δy, or what holds the prescribed velocity) and of gravity on it, and the energy that
  // implicit Euler dissipates in its velocity jumps, ½ M_p Σ (Δv_p)².
  double drive_work = 0.0;
  double piston_gravity_work = 0.0;
  double piston_impact_loss = 0.0;
  double initial_piston_kinetic = 0.0;
};

}  // namespace compacta
