// The bookkeeping of the persistent contact rows that both dimensions share (contact_set.cpp,
// contact_set_3d.cpp): merging this step's candidate pairs into last step's rows, inserting
// pairs after a solve, gathering the rows around some pairs. Templates over the row type; the
// geometry of a row (frame, gap, Delassus block) and its law are the dimension's, passed in.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "contact_law.hpp"
#include "settings.hpp"

namespace compacta {

// Cold per-contact bookkeeping, parallel to the rows (16 bytes). The forces of the last solved
// step are the row's impulses divided by Δt.
struct ContactInfo {
  double gap = 0.0;   // h at the start of the step [length]
  bool neck = false;  // a cohesive neck joins the pair
};

struct NeckEvents {
  std::uint64_t formed = 0;
  std::uint64_t broken = 0;
};

// The order of rows and candidates: by (i, j).
inline bool before(std::uint32_t ai, std::uint32_t aj, std::uint32_t bi, std::uint32_t bj) {
  return ai != bi ? ai < bi : aj < bj;
}

inline bool cohesive(const Material& m) {
  return m.cohesion_force > 0.0;
}

// Rebuilds `rows` from this step's `candidates` (both sorted by (i, j)), in place without a
// second copy. Pairs that persist keep impulses and state (keep(old, new)) and their neck; a neck
// breaks once the gap reaches d_c or the pair leaves the candidate list. build(c, row, info)
// sets the frame, gap and Delassus block; material(c) is the pair's law; finish(m, neck, row,
// info) its law's part of the row.
template <class Row, class Candidate, class Keep, class Build, class MaterialOf, class Finish>
NeckEvents merge_candidates(std::vector<Row>& rows, std::vector<ContactInfo>& info,
                            std::span<const Candidate> candidates, NeckFormation formation,
                            Keep&& keep, Build&& build, MaterialOf&& material, Finish&& finish) {
  // Pass 1, front to back: keep only the old rows whose pair is still a candidate (the write
  // index never passes the read index); a dropped pair's neck breaks.
  NeckEvents events;
  std::size_t kept = 0;
  {
    std::size_t k = 0;
    for (std::size_t o = 0; o < rows.size(); ++o) {
      const Row& r = rows[o];
      while (k < candidates.size() && before(candidates[k].i, candidates[k].j, r.i, r.j)) ++k;
      if (k < candidates.size() && candidates[k].i == r.i && candidates[k].j == r.j) {
        if (kept != o) {
          rows[kept] = rows[o];
          info[kept] = info[o];
        }
        ++kept;
      } else if (info[o].neck) {
        ++events.broken;
      }
    }
  }
  // Pass 2, back to front: every kept row is a candidate, so the slot written (k) is never
  // before the kept row still to be read (o − 1 ≤ k).
  rows.resize(candidates.size());
  info.resize(candidates.size());
  std::size_t o = kept;
  for (std::size_t k = candidates.size(); k-- > 0;) {
    const Candidate& c = candidates[k];
    const bool persists = o > 0 && rows[o - 1].i == c.i && rows[o - 1].j == c.j;
    Row row{};
    ContactInfo row_info{};
    bool old_neck = false;
    if (persists) {
      --o;
      keep(rows[o], row);
      old_neck = info[o].neck;
    }
    build(c, row, row_info);
    const Material& m = material(c);
    const bool in_range = row_info.gap < m.cohesion_range;
    bool neck = false;
    if (cohesive(m)) {
      if (formation == NeckFormation::within_range) {
        neck = in_range;
      } else {
        neck = persists && old_neck && in_range;
      }
    }
    if (old_neck && !neck) ++events.broken;
    if (!old_neck && neck) ++events.formed;
    finish(m, neck, row, row_info);
    rows[k] = row;
    info[k] = row_info;
  }
  return events;
}

// Adds rows for pairs without one (sorted by (i, j)), open with zero impulses and no neck,
// keeping every other row as it is; merged from the back, in place.
template <class Row, class Candidate, class Build, class MaterialOf, class Finish>
void insert_pairs(std::vector<Row>& rows, std::vector<ContactInfo>& info,
                  std::span<const Candidate> added, Build&& build, MaterialOf&& material,
                  Finish&& finish) {
  if (added.empty()) return;
  std::size_t old = rows.size();
  std::size_t a = added.size();
  rows.resize(old + a);
  info.resize(old + a);
  for (std::size_t k = old + a; k-- > 0;) {
    const bool take_added = a > 0 && (old == 0 || before(rows[old - 1].i, rows[old - 1].j,
                                                         added[a - 1].i, added[a - 1].j));
    if (!take_added) {
      --old;
      if (k != old) {
        rows[k] = rows[old];
        info[k] = info[old];
      }
      continue;
    }
    --a;
    const Candidate& c = added[a];
    Row& row = rows[k];
    ContactInfo& row_info = info[k];
    row = Row{};
    row_info = ContactInfo{};
    build(c, row, row_info);
    finish(material(c), false, row, row_info);
  }
}

// Gives a neck to every row k without one for which form(k) holds; returns how many formed.
template <class Row, class Form>
std::uint64_t form_necks_where(std::span<Row> rows, std::vector<ContactInfo>& info, Form&& form) {
  std::uint64_t formed = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (info[k].neck || !form(k)) continue;
    info[k].neck = true;
    ++formed;
  }
  return formed;
}

// The rows within two rows of some pairs (ContactSet::gather_near), gathered for a solve.
template <class Row>
struct BasicNearRows {
  std::vector<std::uint8_t> ring;    // per body: 1 a body of the pairs, 2 and 3 the next rings
  std::vector<std::uint32_t> index;  // of each gathered row in the contact set's rows
  std::vector<Row> rows;             // the gathered rows: the problem to solve
};

// Gathers into near.rows every row that touches a body of the pairs or a body one row away
// from them; bodies for which passes_on(b) is false (infinite mass) pass nothing on.
template <class Row, class Candidate, class PassesOn>
void gather_near_rows(std::span<const Row> rows, std::span<const Candidate> pairs,
                      std::uint32_t bodies, PassesOn&& passes_on, BasicNearRows<Row>& near) {
  near.ring.assign(bodies, 0);
  for (const auto& c : pairs) near.ring[c.i] = near.ring[c.j] = 1;
  for (std::uint8_t ring = 1; ring <= 2; ++ring) {
    const auto next = static_cast<std::uint8_t>(ring + 1);
    for (const auto& r : rows) {
      if (near.ring[r.i] == ring && passes_on(r.i) && near.ring[r.j] == 0) near.ring[r.j] = next;
      if (near.ring[r.j] == ring && passes_on(r.j) && near.ring[r.i] == 0) near.ring[r.i] = next;
    }
  }
  near.index.clear();
  near.rows.clear();
  for (std::uint32_t k = 0; k < rows.size(); ++k) {
    const std::uint8_t a = near.ring[rows[k].i], b = near.ring[rows[k].j];
    if ((a != 0 && a <= 2) || (b != 0 && b <= 2)) {
      near.index.push_back(k);
      near.rows.push_back(rows[k]);
    }
  }
}

}  // namespace compacta
