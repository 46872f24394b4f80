// Stage 1 of the step: candidate pairs from a cell list (PHYSICS.md §2, "alert distance").
// O(N) per step: disks are bucketed by a counting sort into square cells of side at least
// 2 r_max + the widest per-pair alert, so every candidate pair lies in adjacent cells.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "bodies.hpp"

namespace compacta {

// A pair (i, j) whose gap is below its alert distance. For a disk pair i < j; for a wall pair i
// is the wall. image is the periodic image of body j that interacts: x_j + image·L_x
// (image ∈ {−1, 0, +1}; 0 without a periodic boundary).
struct CandidatePair {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  std::int32_t image = 0;
};

struct NeighbourSearchSettings {
  double alert = 0.1;  // gap below which every pair is a candidate [length]
  bool periodic_x = false;
  double period_x = 0.0;
  // Per-pair widening (PHYSICS.md §2, M3). With time_step > 0 the pair (i, j) is a candidate when
  //     h < alert + Δt·max(0, −u_n) + extension[i] + extension[j],
  // u_n = (v_j − v_i)·n the normal velocity of the pair at the start of the step (the bodies'
  // velocities as they are when find() runs), extension[b] ≥ 0 per body [length] (empty: 0).
  // time_step = 0 and no extension: one alert distance for every pair.
  double time_step = 0.0;
  std::span<const double> extension{};
};

class NeighbourSearch {
 public:
  // Fills `out` with every candidate pair, sorted by (i, j): the order is a function of the
  // positions (and velocities) alone, which keeps the step deterministic.
  void find(const Bodies& bodies, const NeighbourSearchSettings& s,
            std::vector<CandidatePair>& out);

  // After find(), while the positions are unchanged: calls f(d) for every disk d (a body index)
  // whose cell lies within `radius` of the point x in each axis (a superset of the disks whose
  // centre is within `radius`; periodic columns each once).
  template <class F>
  void for_each_near(Vec2 x, double radius, F&& f) const;

 private:
  // Scratch reused from step to step (no allocation in steady state).
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> sorted_;  // body indices of the disks, in cell order
  // The grid of the last find().
  int nx_ = 0, ny_ = 0;
  double wx_ = 1.0, wy_ = 1.0, ox_ = 0.0, oy_ = 0.0;
  bool periodic_ = false;
};

template <class F>
void NeighbourSearch::for_each_near(Vec2 x, double radius, F&& f) const {
  if (nx_ == 0 || ny_ == 0) return;
  const auto cell = [](double c, double origin, double width, int count) {
    const double k = std::floor((c - origin) / width);
    if (!(k >= 0.0)) return 0;
    if (k >= count - 1) return count - 1;
    return static_cast<int>(k);
  };
  const int cx = cell(x.x, ox_, wx_, nx_);
  const int cy = cell(x.y, oy_, wy_, ny_);
  // Cells one beyond the covering range: a centre clamped into an edge cell stays covered.
  const int rx = static_cast<int>(std::min<double>(nx_, std::ceil(radius / wx_))) + 1;
  const int ry = static_cast<int>(std::min<double>(ny_, std::ceil(radius / wy_))) + 1;
  const auto visit_column = [&](int col) {
    for (int row = std::max(0, cy - ry); row <= std::min(ny_ - 1, cy + ry); ++row) {
      const auto c = static_cast<std::size_t>(row) * static_cast<std::size_t>(nx_) +
                     static_cast<std::size_t>(col);
      for (auto e = cell_start_[c]; e < cell_start_[c + 1]; ++e) f(sorted_[e]);
    }
  };
  if (periodic_ && 2 * rx + 1 >= nx_) {
    for (int col = 0; col < nx_; ++col) visit_column(col);
  } else {
    for (int col = cx - rx; col <= cx + rx; ++col) {
      if (periodic_) {
        visit_column((col + nx_) % nx_);
      } else if (col >= 0 && col < nx_) {
        visit_column(col);
      }
    }
  }
}

}  // namespace compacta
