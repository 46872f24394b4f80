// The shock compaction of the benchmarks, the scene the LAMMPS peer runs in its soft version
// (shared/peers/lammps): a 1000-disk cohesive ballistic deposit, L_x = 40 diameters, no gravity,
// a frictionless floor and a light frictionless piston that applies the full stress σ̃ at t = 0
// (PHYSICS.md §6); the run ends when the system is at rest by the runner's rule.
//
// It is built from a Scenario through the same functions as `compacta run`, so the benchmark
// and the command line run the same physics; shock_scenario() is the scenario file's content.
#pragma once

#include <cstdint>
#include <memory>

#include "rest_rule.hpp"
#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta::bench {

struct ShockBenchSettings {
  int count = 1000;            // N [1]
  double stress_tilde = 1.0;   // σ̃ = σ r/F_c [1]
  double period_x = 80.0;      // L_x = 40 d [length] (r = 1), as the LAMMPS peer
  double piston_ratio = 0.02;  // M_p / total particle mass: 20 grain masses, as the LAMMPS peer
  std::uint64_t seed = 12345;
  double time_step = Scenario{}.time_step;    // Δt [time], the scenario default
  double friction = 0.3;                      // μ [1]
  double rolling_friction = 0.1;              // μ_r [1]
  RollingLaw rolling_law = RollingLaw::load;  // as the LAMMPS peer (the scenarios' default: neck)
  SolverSettings solver = Scenario{}.solver;  // the scenario defaults
  RestRule rest_rule = ProtocolSpec{}.rest_rule;
};

// The scenario (examples/shock.toml style) of these settings; outputs kept minimal.
Scenario shock_scenario(const ShockBenchSettings& s);

// The World at t = 0 of a scenario, exactly as `compacta run` builds it.
struct ShockScene {
  std::unique_ptr<World> world;
  scenes::CompactionBox box;
  Scenario scenario;
};
ShockScene make_shock_scene(const Scenario& s);

// The runner's rest rule (run/rest_rule.hpp), the scenario's protocol.rest_* settings.
class RestDetector {
 public:
  explicit RestDetector(const Scenario& s) : s_(s) {}
  // Call after every step; true once at rest.
  bool at_rest(const ShockScene& scene);

 private:
  const Scenario& s_;
  RestState state_;
};

}  // namespace compacta::bench
