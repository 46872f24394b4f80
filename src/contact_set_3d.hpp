// Stage 2 of the 3D step: the persistent sphere contacts and their per-step rows (issue 14), the
// counterpart of contact_set.hpp. The bookkeeping (which rows persist, necks, insertion, the rows
// around some pairs) is the one of contact_rows.hpp; what is 3D here is the frame (the normal n
// from i to j, the tangent plane), the gap and the Delassus block (contact_law_3d.hpp).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "bodies_3d.hpp"
#include "contact_row_3d.hpp"
#include "contact_rows.hpp"
#include "neighbour_search_3d.hpp"
#include "settings.hpp"

namespace compacta {

using NearRows3 = BasicNearRows<ContactRow3>;

class ContactSet3 {
 public:
  // As ContactSet::update: rows rebuilt from this step's candidates, persisting pairs keep
  // impulses, state and neck; a neck breaks once the gap reaches d_c.
  NeckEvents update(std::span<const CandidatePair3> candidates, const Bodies3& bodies,
                    const WorldSettings& settings, const Periodicity3& box);
  // Applies the impulses of the rows to the bodies (warm start), or zeroes them.
  void warm_start(Bodies3& bodies, bool enabled);
  std::uint64_t form_necks_on_contact(const Bodies3& bodies, const WorldSettings& settings);
  std::uint64_t form_necks_within(double max_gap, const Bodies3& bodies,
                                  const WorldSettings& settings);
  // As ContactSet::find_closing_pairs (stage 5b, M3): the pairs without a row that the solved
  // velocities close, sorted by (i, j).
  void find_closing_pairs(const NeighbourSearch3& search, const Bodies3& bodies,
                          std::span<const Vec3> free_velocity, std::span<const double> extension,
                          const WorldSettings& settings, const Periodicity3& box,
                          std::vector<CandidatePair3>& out) const;
  void insert(std::span<const CandidatePair3> added, const Bodies3& bodies,
              const WorldSettings& settings, const Periodicity3& box);
  void gather_near(std::span<const CandidatePair3> pairs, const Bodies3& bodies,
                   NearRows3& near) const;
  void scatter_near(const NearRows3& near);

  std::span<ContactRow3> rows() { return rows_; }
  std::span<const ContactRow3> rows() const { return rows_; }
  std::span<const ContactInfo> info() const { return info_; }
  std::size_t size() const { return rows_.size(); }

 private:
  std::vector<ContactRow3> rows_;
  std::vector<ContactInfo> info_;
};

const Material& pair_material(const Bodies3& bodies, std::uint32_t i, std::uint32_t j,
                              const WorldSettings& settings);

// x_j's periodic image of a candidate pair relative to x_i: image_x L_x x̂ + image_z L_z ẑ.
inline Vec3 image_shift(const CandidatePair3& c, const Periodicity3& box) {
  return {c.image_x * box.period_x, 0.0, c.image_z * box.period_z};
}

}  // namespace compacta
