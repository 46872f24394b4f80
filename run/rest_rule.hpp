// When a shock, V_min or quasi-static run is at rest (docs/formats.md, "When a run ends"): the
// one rest rule of the runner and of the benchmarks.
#pragma once

#include <cstdint>

#include "scenario.hpp"

namespace compacta {

// What the rule reads after a step.
struct RestSample {
  double piston_y = 0.0;       // [length]
  double piston_vy = 0.0;      // [length/time]
  double kinetic = 0.0;        // kinetic energy per particle, free spins left out [F_c r]
  double piston_stress = 0.0;  // stress of the particles on the piston [force/length]
  bool converged = true;       // the step met the solver tolerance
};

// The rule's memory: trivially copyable (it is part of a run's checkpoint).
struct RestState {
  std::uint64_t quiet_steps = 0;   // strict: consecutive steps within every bound
  std::uint64_t window_steps = 0;  // settled: steps of the current window
  double window_y0 = 0.0;          // settled: piston height at the window's start
  double window_kinetic = 0.0;     // settled: sums over the window (kinetic: reported only)
  double window_stress = 0.0;
  // settled: the last complete window's means (reported in summary.json, "rest_window").
  double last_speed = 0.0, last_kinetic = 0.0, last_stress = 0.0;
  std::uint64_t windows = 0;  // complete windows so far
};

// The bounds of the rule in the run's units.
struct RestBounds {
  std::uint64_t steps = 1;    // rest_time / Δt
  double time_step = 0.0;     // Δt
  double velocity = 0.0;      // rest_velocity
  double kinetic = 0.0;       // rest_energy F_c r
  double load = 0.0;          // the stress the particles must carry [force/length]
  double stress_floor = 0.0;  // F_c / r: the balance is relative to max(load, floor)
  double stress_tolerance = 0.0;
  bool check_balance = true;      // false under strain control
  bool require_converged = true;  // strict only
};

RestBounds rest_bounds(const Scenario& s, double load);

// Adds a step's sample; true once the run is at rest.
bool rest_after_step(RestRule rule, const RestBounds& b, const RestSample& x, RestState& st);

}  // namespace compacta
