// The 3D engine's library API (issue 14): spheres with Coulomb, rolling and torsion friction and
// cohesive necks, fixed planes and a piston, periodic in x and z. y is vertical as in 2D: gravity
// WorldSettings::gravity = (g_x, g_y) acts as (g_x, g_y, 0), the piston moves along y. The step
// is the 2D step (step.cpp, the same stages in the same order) over the 3D stages; the contact
// problem is solved by the same solver core (solver_kernel.hpp) with the 3D row.
//
// Not done yet in 3D: every SolverAcceleration but none (refused with std::invalid_argument);
// checkpoints (write_state/read_state).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "bodies_3d.hpp"
#include "contact_set_3d.hpp"
#include "neighbour_search_3d.hpp"
#include "rng.hpp"
#include "settings.hpp"
#include "solver.hpp"
#include "world.hpp"

namespace compacta {

// A contact as the user sees it. Forces and torques are those acting on body b (the opposite
// acts on a); the contact point lies midway across the gap.
struct ContactView3 {
  BodyId a, b;
  Vec3 normal{};               // from a to b
  Vec3 point{};                // in b's periodic image frame of a
  double gap = 0;              // h at the start of the last step [length]
  double force_n = 0.0;        // R_n, compressive > 0 [force]
  Vec3 force_t{};              // R_t, in the tangent plane [force]
  Vec3 torque_r{};             // T_r, rolling torque, tangent plane [force·length]
  double torque_o = 0.0;       // T_o, torsion torque about the normal [force·length]
  std::uint8_t state = kOpen;  // ContactState bits, kTwisting included
  bool neck = false;
};

class World3 {
 public:
  // period_z > 0: periodic in z with L_z = period_z (x as WorldSettings::periodic_x).
  explicit World3(const WorldSettings& settings = {}, double period_z = 0.0);

  BodyId add_sphere(const SphereDef& def);
  BodyId add_plane(const PlaneDef& def);
  // The piston of PistonDef: a horizontal plane at height def.y with normal −ŷ; its force drive
  // is the force F itself (F = σ L_x L_z for a stress σ).
  BodyId add_piston(const PistonDef& def);

  void set_external_force(BodyId b, Vec3 force, Vec3 torque = {});
  void set_piston_force(BodyId piston, double force);
  void set_piston_velocity(BodyId piston, double velocity_y);
  // Gives a neck to every cohesive pair whose gap is below max_gap (< d_c).
  std::uint64_t form_necks(double max_gap);

  // Advances by one time step Δt: the stages of World::step (step.cpp).
  StepStats step();

  double time() const { return time_; }
  const WorldSettings& settings() const { return settings_; }
  const Periodicity3& box() const { return box_; }
  const Bodies3& bodies() const { return bodies_; }
  std::uint32_t body_count() const { return bodies_.size(); }
  Vec3 position(BodyId b) const { return bodies_.pose[b.index].x; }
  Quaternion orientation(BodyId b) const { return bodies_.pose[b.index].q; }
  Vec3 velocity(BodyId b) const { return bodies_.velocity[b.index].v; }
  Vec3 angular_velocity(BodyId b) const { return bodies_.velocity[b.index].w; }
  double mass(BodyId b) const { return bodies_.info[b.index].mass; }
  double inertia(BodyId b) const { return bodies_.info[b.index].inertia; }
  double radius(BodyId b) const { return bodies_.mass[b.index].radius; }
  void set_velocity(BodyId b, Vec3 v, Vec3 w);

  // Contacts of the last step.
  std::vector<ContactView3> contacts() const;
  // Sum of the contact forces of the last step on body b [force], and of their torques about
  // its centre [force·length].
  Vec3 contact_force_on(BodyId b) const;
  Vec3 contact_torque_on(BodyId b) const;
  const RunStats& run_stats() const { return run_; }
  const StepStats& last_step() const { return last_; }
  const ContactSet3& contact_set() const { return contacts_; }
  // Clocks on the stages of step() (step_profile.hpp), as World::set_profile.
  void set_profile(StepProfile* profile) { profile_ = profile; }

 private:
  using SolverContextType = SolverContext3;  // the solver context of this dimension (step.cpp)
  friend struct StepStages;                  // step.cpp
  double alert_distance() const;
  double base_alert_distance() const;
  void find_contacts(double alert);
  void find_contacts_per_pair(double alert);
  SolveStats solve_contacts();
  SolveStats solve_around(std::span<const CandidatePair3> added);
  void warm_start();
  void store_forces();
  NeckEvents update_contacts();
  void find_closing_pairs();  // into added_
  void insert_added();
  void move_bodies();

  WorldSettings settings_;
  Periodicity3 box_;
  Bodies3 bodies_;
  NeighbourSearch3 search_;
  std::vector<CandidatePair3> candidates_;
  ContactSet3 contacts_;
  Rng rng_;
  std::vector<Vec3> free_velocity_;
  std::vector<double> extension_;
  std::vector<CandidatePair3> added_;
  NearRows3 near_;
  double time_ = 0.0;
  StepStats last_;
  RunStats run_;
  StepProfile* profile_ = nullptr;
};

}  // namespace compacta
