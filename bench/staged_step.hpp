// The time step of src/step.cpp, stage by stage with a clock on each stage: the benchmarks'
// counterpart of Box2D's b2Profile. It runs the engine's own stage functions (integrate.hpp,
// neighbour_search.hpp, contact_set.hpp, the solvers) on a copy of a World's bodies, so the
// solver time can be measured apart from the rest of the step. It performs World::step's stages
// in World::step's order, stage 5b (rows for the pairs the solved velocities close, and the solve
// resumed around them) included, so a World that has not stepped yet and its StagedWorld give the
// same bits; `compacta-bench-pile --check` verifies it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "contact_set.hpp"
#include "neighbour_search.hpp"
#include "rng.hpp"
#include "settings.hpp"
#include "solver.hpp"
#include "world.hpp"

namespace compacta::bench {

// Seconds spent in each stage, summed over the steps since the last reset.
struct StageTimes {
  double integrate = 0.0;   // stages 1 and 6: free velocities, positions
  double search = 0.0;      // stage 2: candidate pairs
  double contacts = 0.0;    // stage 3: persistent contacts, frames, Delassus blocks
  double warm_start = 0.0;  // stage 4
  double solve = 0.0;       // stage 5: the solve over all rows
  // Stage 5b: the check for pairs the solved velocities close, their rows, the solves resumed
  // around them and, if rows were added to a converged solve, the solve over all rows again.
  double resolve = 0.0;
  double store = 0.0;  // stage 7: forces kept, necks formed on contact
  double total() const {
    return integrate + search + contacts + warm_start + solve + resolve + store;
  }
};

// Stage 5b of the last step: what it did.
struct ResolveStats {
  int rounds = 0;           // rounds that added rows (at most 64)
  std::uint32_t added = 0;  // rows added
  int sweeps = 0;           // sweeps of the resumed solves and of the final solve
  bool full_solve = false;  // the solve over all rows ran again
};

class StagedWorld {
 public:
  // Copies the bodies and settings of a World at its current state (contacts start empty, as
  // in a World that has not stepped yet).
  explicit StagedWorld(const World& world);

  // One step; the stats are World::step's (sweeps of stages 5 and 5b together).
  SolveStats step();

  const Bodies& bodies() const { return bodies_; }
  const ContactSet& contact_set() const { return contacts_; }
  const WorldSettings& settings() const { return settings_; }
  void set_solver(const SolverSettings& s) { settings_.solver = s; }
  std::size_t candidates() const { return candidates_.size(); }
  const ResolveStats& last_resolve() const { return resolve_; }
  StageTimes times;

 private:
  WorldSettings settings_;
  Bodies bodies_;
  NeighbourSearch search_;
  std::vector<CandidatePair> candidates_;
  ContactSet contacts_;
  Rng rng_;
  // World's scratch of the step: free velocities, alert extensions, added pairs, the rows of a
  // resumed solve.
  std::vector<Vec2> free_velocity_;
  std::vector<double> extension_;
  std::vector<CandidatePair> added_;
  NearRows near_;
  ResolveStats resolve_;

  SolveStats solve(std::span<ContactRow> rows);
};

// Contacts of a contact set held closed (R̂_n > 0 or at the bound): the touching contacts that
// Box2D counts.
std::uint32_t closed_contacts(const ContactSet& contacts);

}  // namespace compacta::bench
