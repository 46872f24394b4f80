// The time step of src/step.cpp, stage by stage with a clock on each stage: the benchmarks'
// counterpart of Box2D's b2Profile. It runs the engine's own stage functions (integrate.hpp,
// neighbour_search.hpp, contact_set.hpp, the solvers) on a copy of a World's bodies, so the
// solver time can be measured apart from the rest of the step. For scenes without cohesion
// (the pile) it gives the same bits as World::step; `compacta-bench-pile --check` verifies it.
#pragma once

#include <cstdint>
#include <vector>

#include "contact_set.hpp"
#include "neighbour_search.hpp"
#include "rng.hpp"
#include "settings.hpp"
#include "solver_nlgs.hpp"
#include "world.hpp"

namespace compacta::bench {

// Seconds spent in each stage, summed over the steps since the last reset.
struct StageTimes {
  double integrate = 0.0;   // stages 1 and 6: free velocities, positions
  double search = 0.0;      // stage 2: candidate pairs
  double contacts = 0.0;    // stage 3: persistent contacts, frames, Delassus blocks
  double warm_start = 0.0;  // stage 4
  double solve = 0.0;       // stage 5
  double store = 0.0;       // stage 7: forces kept
  double total() const { return integrate + search + contacts + warm_start + solve + store; }
};

class StagedWorld {
 public:
  // Copies the bodies and settings of a World at its current state (contacts start empty, as
  // in a World that has not stepped yet).
  explicit StagedWorld(const World& world);

  SolveStats step();

  const Bodies& bodies() const { return bodies_; }
  const ContactSet& contact_set() const { return contacts_; }
  const WorldSettings& settings() const { return settings_; }
  void set_solver(const SolverSettings& s) { settings_.solver = s; }
  std::size_t candidates() const { return candidates_.size(); }
  StageTimes times;

 private:
  WorldSettings settings_;
  Bodies bodies_;
  NeighbourSearch search_;
  std::vector<CandidatePair> candidates_;
  ContactSet contacts_;
  Rng rng_;
  std::vector<std::uint32_t> order_;
};

// Contacts of a contact set held closed (R̂_n > 0 or at the bound): the touching contacts that
// Box2D counts.
std::uint32_t closed_contacts(const ContactSet& contacts);

}  // namespace compacta::bench
