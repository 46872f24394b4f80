// A compaction scenario: everything one run needs, as plain structs with units and defaults.
// A scenario file (TOML) is these structs serialised; the key list in scenario_keys.cpp drives
// the parser, the validation, `compacta --help` and the resolved scenario.toml of every run.
// The defaults of the engine's settings (the Material, SolverSettings and WorldSettings fields
// below) are not written here: they are the scenario defaults of src/settings_fields.hpp, the
// one table that says where and why a scenario's default is not the engine's.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "settings.hpp"
#include "settings_fields.hpp"

namespace compacta {

enum class PackingKind : std::uint8_t { ballistic, fractal, file };
enum class ProtocolKind : std::uint8_t { shock, strain, vmin, quasistatic };
// How a run decides that it is at rest (docs/formats.md, "When a run ends").
enum class RestRule : std::uint8_t {
  // Window means over rest_time, blind to the solver's jitter: the mean piston speed (net
  // displacement over the window / rest_time) below rest_velocity and the mean stress of the
  // particles on the piston against the load. Windows follow each other. No kinetic bound.
  settled,
  // Every step of rest_time: converged (unless rest_converged is false), |piston velocity|,
  // kinetic energy and stress balance each below their bounds (the rule before 2026-12-16).
  strict,
};

struct PackingSpec {
  PackingKind kind = PackingKind::ballistic;
  int count = 400;                // N, number of disks (ballistic) [1]
  double radius = 1.0;            // r [length]
  double density = 1.0;           // ρ [mass/length²]
  double capture_distance = 0.0;  // r_capt of the ballistic deposit [length]
  int fractal_levels = 3;         // recursion depth k of the fractal packing [1]
  int fractal_generator = 3;      // g: sub-blocks per side of a level (3: Sierpinski carpet) [1]
  int fractal_base_block = 1;     // b₀: side of the solid level-0 block [disks]
  int fractal_tiles_x = 1;        // level-k blocks side by side [1]
  int fractal_tiles_y = 1;        // level-k blocks stacked [1]
  std::string file;               // CSV packing (kind = file), relative to the scenario file
};

struct BoxSpec {
  // L_x [length]; ignored when aspect_ratio > 0
  double period_x = scenario_default_of(world_fields, &WorldSettings::period_x);
  // L_y/L_x of the initial deposit; > 0 chooses L_x for the given N from the measured solid
  // fraction of ballistic deposits (0 = use period_x) [1]
  double aspect_ratio = 0.0;
};

struct PistonSpec {
  double mass = 0.0;        // M_p [mass]; 0 = mass_ratio × total particle mass
  double mass_ratio = 1.0;  // M_p in units of the total particle mass [1]
};

struct ProtocolSpec {
  ProtocolKind kind = ProtocolKind::shock;
  double stress = 1.0;                // σ̃ = σ r/F_c applied by the piston (shock, vmin) [1]
  double velocity = 0.05;             // piston speed of strain control [length/time]
  double final_solid_fraction = 0.8;  // strain control stops at this ν [1]
  double max_stress = 1e3;            // strain control stops when σ̃_y exceeds it [1]
  double stress_start = 0.01;         // quasi-static: first σ̃ level [1]
  double stress_end = 10.0;           // quasi-static: last σ̃ level [1]
  int levels = 10;                    // quasi-static: number of log-spaced levels [1]
  double max_time = 1e4;              // a run (or a quasi-static level) stops at this time [time]
  // At rest: during rest_time, every step converged (unless rest_converged is false), the kinetic
  // energy per particle (free spins of untouched disks left out) below rest_energy, |piston
  // velocity| below rest_velocity, and the stress of the particles on the piston within
  // rest_stress_tolerance × max(load, F_c/r) of the load (applied stress + piston weight).
  double rest_energy = 1e-8;            // [F_c r] per particle
  double rest_velocity = 1e-4;          // [length/time]
  double rest_stress_tolerance = 5e-2;  // [1] (forces converge to ~10²–10³ ε, docs/formats.md)
  double rest_time = 1.0;               // [time]
  bool rest_converged = true;           // strict: require converged steps (off: V_min studies)
  RestRule rest_rule = RestRule::settled;
};

struct OutputSpec {
  double series_interval = 0.1;   // time between rows of series.csv [time]
  double profile_interval = 1.0;  // time between profiles [time]; 0 = none
  int profile_bins = 40;          // bins of the profiles along y [1]
  double vtk_interval = 0.0;      // time between ParaView frames [time]; 0 = first and last only
  bool png = true;                // pictures of the initial and final states
  double png_interval = 0.0;      // time between pictures/frame_*.png [time]; 0 = none
  int checkpoint_steps = 5000;    // steps between checkpoints [1]; 0 = none
  bool progress = true;           // progress bar on a terminal
};

struct AnalysisSpec {
  double nu_max = 0.0;  // ν_max of the V_min run for the volume excess (0 = unknown) [1]
};

struct Scenario {
  std::uint64_t seed = 1;  // seed of the packing and of the solver's sweep order
  // 2: disks (World); 3: spheres (World3, issue 14): L_z = L_x, densities per volume, σ̃ = σ r²/F_c
  // (run/runner_3d.cpp; what 3D runs do not do yet is listed in docs/formats.md).
  int dimension = 2;
  PackingSpec packing{};
  // μ = 0.3, F_c = 1, rolling resistance the neck's bending strength (M8b) with μ_r = 1, chosen
  // by the rolling study (issue 10, docs/studies.md "The rolling law and μ_r"): the scenario
  // defaults of settings_fields.hpp. Walls keep Material's own default (frictionless,
  // non-cohesive, law load, μ_r = 0).
  Material particles = with_scenario_defaults<Material>(material_fields);
  Material floor{};  // bottom wall
  Material piston_material{};
  BoxSpec box{};
  PistonSpec piston{};
  ProtocolSpec protocol{};
  // Δt [time] and the solver (settings_fields.hpp): ε = 10⁻³ and Δt = 10⁻² give the
  // ensemble-mean ν of ε = 10⁻⁵, Δt = 5·10⁻³ within its standard error (docs/performance.md,
  // "Converged defaults"); solver.seed 0 takes the scenario's seed.
  double time_step = scenario_default_of(world_fields, &WorldSettings::time_step);
  SolverSettings solver = with_scenario_defaults<SolverSettings>(solver_fields);
  // Lower bound of the per-pair alert distance in particle radii (WorldSettings::alert_distance
  // = solver_alert_distance × r) [r]; the engine's default length for r = 1.
  double solver_alert_distance = scenario_default_of(world_fields, &WorldSettings::alert_distance);
  double gravity = 0.0;  // g along −y [length/time²]; the engine's (0, 0)
  NeckFormation neck_formation = scenario_default_of(world_fields, &WorldSettings::neck_formation);
  OutputSpec output{};
  AnalysisSpec analysis{};
  std::string source_dir;                // directory of the scenario file (not a key)
  std::string source_file;               // the scenario file as named (not a key; messages)
  std::map<std::string, int> key_lines;  // line of each key set in the file (not a key)
};

// The scenario's stress unit (paper Eq. 3): σ̃ = σ r^(d−1)/F_c, with r = packing.radius and
// F_c = particles.cohesion_force: σ r/F_c for disks, σ r²/F_c for spheres. Every σ ↔ σ̃ of run/
// goes through these three.
inline double stress_scale(const Scenario& s) {
  const double r = s.packing.radius;
  return (s.dimension == 3 ? r * r : r) / s.particles.cohesion_force;  // r^(d−1)/F_c
}
inline double sigma_tilde_of(const Scenario& s, double sigma) {
  return sigma * stress_scale(s);
}
inline double sigma_of(const Scenario& s, double sigma_tilde) {
  const double r = s.packing.radius;
  return sigma_tilde * s.particles.cohesion_force / (s.dimension == 3 ? r * r : r);
}

// The scenario default solver.acceleration (newton) is a 2D method: a 3D scenario that holds it
// without naming it (no solver.acceleration key) gets none (docs/settings.md); one that names an
// acceleration other than none is refused by the 3D run.
inline void apply_3d_solver_default(Scenario& s) {
  if (s.dimension == 3 && s.solver.acceleration == SolverAcceleration::newton &&
      !s.key_lines.contains("solver.acceleration")) {
    s.solver.acceleration = SolverAcceleration::none;
  }
}

}  // namespace compacta
