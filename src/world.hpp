// The engine's library API: create bodies, step, read state and contact forces.
// The scenario, study and benchmark code all use this header and nothing below it.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <span>
#include <vector>

#include "bodies.hpp"
#include "contact_set.hpp"
#include "neighbour_search.hpp"
#include "rng.hpp"
#include "settings.hpp"
#include "solver.hpp"
#include "step_profile.hpp"

namespace compacta {

// Per-step report of the solver (PHYSICS.md §5): nothing is hidden, a capped step says so.
struct StepStats {
  int sweeps = 0;
  double residual = 0.0;
  bool converged = true;
  std::uint32_t contacts = 0;  // rows in the contact problem (candidate pairs)
  std::uint32_t closed = 0;    // of them held closed (h' = 0)
  std::uint64_t necks_formed = 0;
  std::uint64_t necks_broken = 0;
  double alert = 0.0;  // lower bound of the per-pair alert distances (M3) [length]
  // Contact-law residual at the end of the step (SolveStats), relative to its mean force.
  double law_residual_max = 0.0;
  double law_residual_mean = 0.0;
};

// Totals since the World was made.
struct RunStats {
  std::uint64_t steps = 0;
  std::uint64_t steps_at_cap = 0;  // steps that stopped at max_sweeps
  std::uint64_t sweeps = 0;
  int max_sweeps_in_a_step = 0;
  double max_residual = 0.0;
  // Contact-law residual (StepStats): the worst step's worst row, and the sum over the steps of
  // the mean over the rows (divide by steps for the run's mean).
  double max_law_residual = 0.0;
  double sum_law_residual_mean = 0.0;
  std::uint64_t necks_formed = 0;
  std::uint64_t necks_broken = 0;
};

// A contact as the user sees it. Forces are those acting on body b (the opposite acts on a).
struct ContactView {
  BodyId a, b;
  Vec2 normal{};          // from a to b
  Vec2 point{};           // contact point (midway across the gap), in b's periodic image frame of a
  double gap = 0;         // h at the start of the last step [length]
  double force_n = 0.0;   // R_n, compressive > 0 [force]
  double force_t = 0.0;   // R_t along t = ẑ × n [force]
  double torque_r = 0.0;  // T_r [force·length]
  std::uint8_t state = kOpen;  // ContactState bits
  bool neck = false;
};

class World {
 public:
  explicit World(const WorldSettings& settings = {});

  BodyId add_disk(const DiskDef& def);
  BodyId add_wall(const WallDef& def);
  BodyId add_piston(const PistonDef& def);

  // Constant external force and torque on a body, besides gravity.
  void set_external_force(BodyId b, Vec2 force, double torque = 0.0);
  // Piston drive: a downward force F (stress control) or a prescribed velocity (strain control).
  void set_piston_force(BodyId piston, double force);
  void set_piston_velocity(BodyId piston, double velocity_y);

  // Gives a neck to every cohesive pair whose gap is below max_gap (< d_c): the state of a
  // deposit whose particles stuck where they touched. Returns the number of necks formed.
  std::uint64_t form_necks(double max_gap);

  // Advances the system by one time step Δt (step.cpp).
  StepStats step();
  // Clocks on the stages of step() (step_profile.hpp), added to *profile from the next step on;
  // nullptr (the default) turns them off. The step's results do not depend on it.
  void set_profile(StepProfile* profile) { profile_ = profile; }
  // Replaces the solver settings from the next step on (benchmarks: settle converged, then time
  // a fixed number of sweeps).
  void set_solver(const SolverSettings& solver) { settings_.solver = solver; }

  // State.
  double time() const { return time_; }
  const WorldSettings& settings() const { return settings_; }
  const Bodies& bodies() const { return bodies_; }
  std::uint32_t body_count() const { return bodies_.size(); }
  Vec2 position(BodyId b) const { return bodies_.pose[b.index].x; }
  double angle(BodyId b) const { return bodies_.pose[b.index].angle; }
  Vec2 velocity(BodyId b) const { return bodies_.velocity[b.index].v; }
  double angular_velocity(BodyId b) const { return bodies_.velocity[b.index].w; }
  double mass(BodyId b) const { return bodies_.info[b.index].mass; }
  double inertia(BodyId b) const { return bodies_.info[b.index].inertia; }
  double radius(BodyId b) const { return bodies_.mass[b.index].radius; }
  void set_velocity(BodyId b, Vec2 v, double w);

  // Contacts of the last step.
  std::vector<ContactView> contacts() const;
  // Sum of the contact forces of the last step on body b [force].
  Vec2 contact_force_on(BodyId b) const;
  const RunStats& run_stats() const { return run_; }
  const StepStats& last_step() const { return last_; }
  // The contact rows of the last step and its candidate pairs (benchmarks).
  const ContactSet& contact_set() const { return contacts_; }
  std::size_t candidate_count() const { return candidates_.size(); }

  // Complete state for checkpoints (state_io.cpp): a World made with the same settings that
  // reads it continues bit-identically. read_state validates every count, index, flag and
  // number before it replaces anything, and throws std::runtime_error on a corrupt snapshot.
  void write_state(std::ostream& out) const;
  void read_state(std::istream& in);

 private:
  using SolverContextType = SolverContext;  // the solver context of this dimension (step.cpp)
  friend struct StepStages;                 // step.cpp: the step, shared with World3
  double alert_distance() const;            // global alert, 4 v_max Δt included (form_necks)
  double base_alert_distance() const;       // max(alert_distance, 2 d_c): every pair below it
  void find_contacts(double alert);
  void find_contacts_per_pair(double alert);
  SolveStats solve_contacts();
  // Resumes the solve on the rows around the pairs just added (step.cpp, stage 5b).
  SolveStats solve_around(std::span<const CandidatePair> added);
  void warm_start();
  void store_forces();
  // The stages of step() that name the dimension's own data (step.cpp).
  NeckEvents update_contacts();
  void find_closing_pairs();  // into added_
  void insert_added();
  void move_bodies();

  WorldSettings settings_;
  Bodies bodies_;
  NeighbourSearch search_;
  std::vector<CandidatePair> candidates_;
  ContactSet contacts_;
  Rng rng_;
  // Scratch of the step (per body): free velocities and alert extensions (M3); pairs added
  // after a solve.
  std::vector<Vec2> free_velocity_;
  std::vector<double> extension_;
  std::vector<CandidatePair> added_;
  NearRows near_;  // the rows solve_around() visits
  double time_ = 0.0;
  StepStats last_;
  RunStats run_;
  StepProfile* profile_ = nullptr;  // not owned; stage clocks of step() when set
};

}  // namespace compacta
