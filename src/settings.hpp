// Settings of the engine: plain structs, every field with its unit and default.
// Units (PHYSICS.md §1): lengths in particle radii r, masses via density ρ, forces in F_c.
// The default unit system is r = 1, ρ = 1, F_c = 1; nothing in the engine assumes it.
#pragma once

#include <cstdint>

#include "vec2.hpp"

namespace compacta {

// Which normal force bounds the rolling torque of a contact (docs/physics.md, M8, M8b).
enum class RollingLaw : std::uint8_t {
  load,  // |T_r| ≤ μ_r r̄ R̂_n, R̂_n = R_n + F_c: resistance in proportion to the load (M8)
  // |T_r| ≤ μ_r r̄ min(R̂_n, F_c) on necked contacts, 0 on the others: the bending strength of
  // the neck, which saturates at μ_r r̄ F_c however hard the contact is pressed (M8b)
  neck,
};

// Contact law parameters of one pair of surfaces (PHYSICS.md §4).
struct Material {
  double friction = 0.0;          // μ, Coulomb friction coefficient [1]
  double rolling_friction = 0.0;  // μ_r, rolling friction coefficient [1]; threshold (M8)/(M8b)
  double torsion_friction = 0.0;  // μ_o, torsion friction coefficient [1] (3D only)
  double cohesion_force = 0.0;    // F_c, tensile strength of a neck [force]; 0 = no cohesion
  double cohesion_range = 1e-3;   // d_c, gap at which a neck breaks [length]
  RollingLaw rolling_law = RollingLaw::load;  // the normal force in the rolling threshold
};

// When a pair acquires the neck that carries F_c (PHYSICS.md §4, [choice]).
enum class NeckFormation : std::uint8_t {
  // A neck forms when the pair touches: at the end of a step whose solution holds the pair
  // closed under compression (R̂_n > 0), or explicitly with World::form_necks. It breaks once
  // the gap reaches d_c. An approaching pair feels no attraction before it touches (paper Sec. 1:
  // necks "form instantaneously ... when two particles come into contact").
  on_contact,
  // Every pair whose gap at the start of the step is below d_c carries F_c, touching or not.
  within_range,
};

// Order in which the Gauss–Seidel sweep visits the contacts (PHYSICS.md §5, docs/physics.md §5).
enum class SweepOrder : std::uint8_t {
  random_each_sweep,  // a fresh seeded permutation every sweep
  random_each_step,   // one seeded permutation per step
  fixed,              // contact list order (sorted by body ids)
  // Symmetric Gauss–Seidel along the compression axis: the contacts sorted by the height y of
  // their midpoint (each key jittered once per step by a seeded uniform ±½ r̄, so that the
  // sweep-order seed still varies the order), from the piston down to the floor, then back up.
  // A load that enters at the piston crosses the whole packing in one sweep.
  symmetric_y,
};

// Which sweep runs stage 5 of the step (docs/performance.md compares them on the same scenes).
enum class SolverMethod : std::uint8_t {
  sequential,  // solver_sequential.cpp: one thread, the rows in SweepOrder
  strips,      // solver_strips.cpp: Gauss–Seidel in strips of the contact graph, parallel
};

// Acceleration of the sweep (solver_anderson.cpp). Every variant keeps the exact contact law of
// each row: the solutions, the fixed points of the sweep, are the same.
enum class SolverAcceleration : std::uint8_t {
  none,
  anderson,  // Anderson mixing of the last `anderson_depth` sweeps, safeguarded and restarted
  // Fixed point on the friction thresholds: thresholds from the current normal impulses held
  // fixed while the box-constrained (Tresca) problem is solved by Anderson-accelerated sweeps,
  // then updated; the step ends on plain sweeps under the live thresholds.
  tresca,
  // The same fixed point with the frozen problem, a convex quadratic program with box
  // constraints, solved by MPRGP (projected conjugate gradients, solver_mprgp.hpp); each frozen
  // solve is followed by plain sweeps under the live thresholds, which the stopping rule tests.
  mprgp,
  // Plain sweeps with, after every `newton_interval` sweeps, a Newton step on the normal
  // impulses of the closed compressive rows, the rest held (sparse LDLᵀ, solver_newton.hpp).
  newton,
};

struct SolverSettings {
  double tolerance = 1e-6;  // ε: stop when Σ|ΔR|/Σ|R| over a sweep is below it [1]
  // A step that meets ε also needs its contact-law residual (M11b, mean over rows) at or below
  // this; tested after each sweep that meets ε (one extra pass each); 0: not tested [1].
  double law_tolerance = 0.0;
  int max_sweeps = 2000;   // cap on sweeps per step; a step that hits it is counted [1]
  int min_sweeps = 1;      // sweeps done before the stopping rule is tested [1]
  bool warm_start = true;  // start from the previous step's impulses of persisting pairs
  SweepOrder order = SweepOrder::random_each_sweep;
  std::uint64_t seed = 1;  // seed of the sweep order, apart from the packing's
  SolverMethod method = SolverMethod::sequential;
  SolverAcceleration acceleration = SolverAcceleration::none;
  int anderson_depth = 5;               // sweeps mixed by Anderson acceleration [1]
  int newton_interval = 8;              // newton: sweeps between two corrections [1]
  double newton_regularisation = 1e-6;  // newton: δ of (W_AA + δ diag W_AA) (M11d) [1]
  // newton: δ of the damped factorization tried when a step with newton_regularisation raises
  // the energy (M11d); 0: no damped step [1]
  double newton_damped_regularisation = 1e-2;
  int tresca_sweeps = 50;  // tresca, mprgp: cap on the sweeps (products) of one frozen problem [1]
  // Compute the contact-law residual at the end of every solve (SolveStats::law_residual_*):
  // one extra pass over the rows.
  bool law_residual = true;
  // strips: threads of the sweep [1] (thread_team.hpp); the results are the same bits for
  // every count.
  int threads = 1;
  // strips: each strip of the parallel sweep holds at least this many rows [1]
  // (docs/performance.md, "The parallel sweep"); changes the visiting order, not the solution.
  int strip_rows = 384;
  // strips: fewer threads on small problems, at least this many contact rows each [1] (a
  // thread with less work would mostly wait at the barriers between the phases).
  int rows_per_thread = 2048;
};

struct WorldSettings {
  double time_step = 1e-3;  // Δt [time]
  Vec2 gravity{};           // g [length/time²]; none by default (PHYSICS.md §1)
  // Periodic boundary in x: positions are wrapped into [0, period_x) and pairs interact through
  // the seam with the minimum image. period_x must exceed twice the largest pair reach.
  bool periodic_x = false;
  double period_x = 0.0;  // L_x [length]
  // Particle–particle contact law. Walls carry their own Material.
  Material particle_material{};
  NeckFormation neck_formation = NeckFormation::on_contact;
  // Lower bound of the per-pair alert distance [length] (PHYSICS.md §2, M3): every pair whose gap
  // is below max(alert_distance, 2 d_c) gets a row. The engine does not widen it globally: each
  // pair's alert adds its own approach in Δt and its bodies' extensions, and after the solve
  // (stage 5b) a pair the solved velocities would close gets a row and the solve resumes around
  // it (up to 64 rounds a step), so no impact is missed: this value trades rows against those
  // rounds. A length: give it in units of the particle radius (scenarios: solver.alert_distance
  // × r), or a scene with every length scaled is not the same scene.
  double alert_distance = 0.1;
  SolverSettings solver{};
};

}  // namespace compacta
