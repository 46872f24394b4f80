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
#include "neighbour_search.hpp"
#include "settings.hpp"

namespace compacta {

// Hot per-step constraint row: everything one Gauss–Seidel update reads and writes (120 bytes).
struct ContactRow {
  std::uint32_t i = 0, j = 0;  // bodies; the impulse acts on j, its opposite on i
  Vec2 n{};                    // unit normal from i to j (t = perp(n))
  double ri = 0.0, rj = 0.0;   // radii turning tangential impulses into torques (0 for walls)
  double w_nn = 0.0, w_tt = 0.0, w_rr = 0.0, w_tr = 0.0;  // Delassus block, §3
  double un_target = 0.0;               // −h/Δt: the normal velocity that closes the gap exactly
  double cohesion_impulse = 0;          // F_c Δt if the pair has a neck, else 0
  double mu = 0.0;                      // μ
  double roll_arm = 0.0;                // μ_r r̄ [length]
  double pn = 0.0, pt = 0.0, pr = 0.0;  // impulses Δt (R_n, R_t, T_r)
  std::uint8_t state = kOpen;
};

// Cold per-contact bookkeeping, parallel to the rows.
struct ContactInfo {
  double gap = 0.0;      // h at the start of the step [length]
  double shift_x = 0.0;  // periodic image offset of body j
  // Forces of the last solved step on body j: normal (compressive > 0), tangential (along t),
  // rolling torque [force, force, force·length]. Warm start reads them.
  double force_n = 0.0, force_t = 0.0, torque_r = 0.0;
  bool neck = false;  // a cohesive neck joins the pair
};

struct NeckEvents {
  std::uint64_t formed = 0;
  std::uint64_t broken = 0;
};

class ContactSet {
 public:
  // Rebuilds the rows from this step's candidates. Pairs that persist keep impulses, state and
  // neck; a neck breaks once the gap reaches d_c (or the pair leaves the candidate list).
  NeckEvents update(std::span<const CandidatePair> candidates, const Bodies& bodies,
                    const WorldSettings& settings);

  // Sets the impulses of persisting pairs to their last forces times Δt and applies them to the
  // bodies (warm start, §5); without warm start every impulse starts at zero.
  void warm_start(Bodies& bodies, double dt, bool enabled);

  // Keeps the solved impulses as forces, for output and the next warm start.
  void store_forces(double dt);

  // After the solve: a pair held closed under compression (R̂_n > 0) forms a neck where its
  // material is cohesive (NeckFormation::on_contact).
  std::uint64_t form_necks_on_contact(const Bodies& bodies, const WorldSettings& settings);

  // Gives a neck to every pair with gap below max_gap whose material is cohesive.
  std::uint64_t form_necks_within(double max_gap, const Bodies& bodies,
                                  const WorldSettings& settings);

  std::span<ContactRow> rows() { return rows_; }
  std::span<const ContactRow> rows() const { return rows_; }
  std::span<const ContactInfo> info() const { return info_; }
  std::size_t size() const { return rows_.size(); }

  void write_state(std::ostream& out) const;
  void read_state(std::istream& in);

 private:
  std::vector<ContactRow> rows_;
  std::vector<ContactInfo> info_;
  std::vector<ContactRow> old_rows_;
  std::vector<ContactInfo> old_info_;
};

// The contact law of the pair (i, j): the particles' material, or the wall's.
const Material& pair_material(const Bodies& bodies, std::uint32_t i, std::uint32_t j,
                              const WorldSettings& settings);

}  // namespace compacta
