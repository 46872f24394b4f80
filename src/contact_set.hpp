// Stage 2 of the step: the persistent contact pairs and their per-step constraint rows.
//
// A contact lives as long as its pair stays a candidate of the neighbour search. It keeps from
// step to step its impulses (warm start), its state and its neck (PHYSICS.md §4). Each step its
// frame is frozen at the start of the step (§2): normal n from i to j, tangent t = ẑ × n, gap h.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <span>
#include <vector>

#include "bodies.hpp"
#include "contact_law.hpp"
#include "contact_rows.hpp"
#include "neighbour_search.hpp"
#include "settings.hpp"

namespace compacta {

// Hot per-step constraint row: everything one Gauss–Seidel update reads and writes (120 bytes).
struct ContactRow {
  std::uint32_t i = 0, j = 0;  // bodies; the impulse acts on j, its opposite on i
  Vec2 n{};                    // unit normal from i to j (t = perp(n))
  double ri = 0.0, rj = 0.0;   // radii turning tangential impulses into torques (0 for walls)
  double w_nn = 0.0, w_tt = 0.0, w_rr = 0.0, w_tr = 0.0;  // Delassus block, §3
  double un_target = 0.0;       // −h/Δt: the normal velocity that closes the gap exactly
  double cohesion_impulse = 0;  // F_c Δt if the pair has a neck, else 0
  double mu = 0.0;              // μ
  // μ_r r̄ [length] under RollingLaw::load; −μ_r r̄ under RollingLaw::neck, whose bound is
  // |roll_arm| min(P̂_n, F_c Δt) (rolling_bound in solver_kernel.hpp, M8b)
  double roll_arm = 0.0;
  double pn = 0.0, pt = 0.0, pr = 0.0;  // impulses Δt (R_n, R_t, T_r)
  std::uint8_t state = kOpen;
};

using NearRows = BasicNearRows<ContactRow>;

class ContactSet {
 public:
  // Rebuilds the rows from this step's candidates. Pairs that persist keep impulses, state and
  // neck; a neck breaks once the gap reaches d_c (or the pair leaves the candidate list). New
  // pairs start with zero impulses.
  NeckEvents update(std::span<const CandidatePair> candidates, const Bodies& bodies,
                    const WorldSettings& settings);

  // Applies the impulses of persisting pairs, those of their last step, to the bodies (warm
  // start, §5); without warm start every impulse is set to zero. (The time step is fixed, so the
  // last impulses are the last forces times Δt.)
  void warm_start(Bodies& bodies, double dt, bool enabled);

  // The solved impulses stay in the rows for output (forces = impulses/Δt) and the next warm
  // start: nothing to do (kept as the stage 7 of the step that the benchmarks time).
  void store_forces(double dt);

  // After the solve: a pair held closed under compression (R̂_n > 0) forms a neck where its
  // material is cohesive (NeckFormation::on_contact).
  std::uint64_t form_necks_on_contact(const Bodies& bodies, const WorldSettings& settings);

  // Gives a neck to every pair with gap below max_gap whose material is cohesive.
  std::uint64_t form_necks_within(double max_gap, const Bodies& bodies,
                                  const WorldSettings& settings);

  // Stage 5b (PHYSICS.md §2, M3): after a solve, the pairs without a row that the solved
  // velocities close, h + Δt u_n' < 0 (or would close at twice their approach speed), sorted by
  // (i, j). Only bodies whose velocity changed during the step by more than extension[b]/Δt
  // (velocity − free_velocity) can close a pair that the per-pair alert left out; the pairs of
  // those bodies are tested exactly. `search` must hold the grid of this step's find().
  void find_closing_pairs(const NeighbourSearch& search, const Bodies& bodies,
                          std::span<const Vec2> free_velocity, std::span<const double> extension,
                          const WorldSettings& settings, std::vector<CandidatePair>& out) const;

  // Adds rows for pairs without one (sorted by (i, j)), open with zero impulses, keeping every
  // other row as it is (its impulses included): the solve can resume from there. The added pairs
  // are outside the cohesion range (their gap exceeds the alert distance ≥ 2 d_c): no neck.
  void insert(std::span<const CandidatePair> added, const Bodies& bodies,
              const WorldSettings& settings);

  // Gathers into near.rows every row that touches a body of the pairs or a body one row away
  // from them (bodies of infinite mass pass nothing on); scatter_near writes them back.
  void gather_near(std::span<const CandidatePair> pairs, const Bodies& bodies,
                   NearRows& near) const;
  void scatter_near(const NearRows& near);

  std::span<ContactRow> rows() { return rows_; }
  std::span<const ContactRow> rows() const { return rows_; }
  std::span<const ContactInfo> info() const { return info_; }
  std::size_t size() const { return rows_.size(); }

  void write_state(std::ostream& out) const;
  // Refuses (std::runtime_error) rows whose indices, order, flags or numbers are not valid for
  // these bodies (state_io.cpp).
  void read_state(std::istream& in, const Bodies& bodies);

 private:
  std::vector<ContactRow> rows_;
  std::vector<ContactInfo> info_;
};

// The contact law of the pair (i, j): the particles' material, or the wall's.
const Material& pair_material(const Bodies& bodies, std::uint32_t i, std::uint32_t j,
                              const WorldSettings& settings);

}  // namespace compacta
