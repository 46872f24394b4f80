// Stage 1 of the 3D step (issue 14): candidate pairs from a cell list, the counterpart of
// neighbour_search.hpp with the same contract. O(N) per step: spheres are bucketed by a counting
// sort into cubic cells of side at least 2 r_max + the widest per-pair alert, so every candidate
// pair lies in adjacent cells. y is vertical (never periodic); x and z may be periodic.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "bodies_3d.hpp"

namespace compacta {

// A pair (i, j) whose gap is below its alert distance. For a sphere pair i < j; for a plane pair
// (a fixed plane or the piston) i is the plane and j the sphere. The periodic image of body j
// that interacts with x_i is x_j + image_x L_x x̂ + image_z L_z ẑ (images ∈ {−1, 0, +1}; 0 on an
// axis that is not periodic, and always 0 for a plane pair).
struct CandidatePair3 {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  std::int16_t image_x = 0;
  std::int16_t image_z = 0;
};

struct NeighbourSearch3Settings {
  double alert = 0.1;  // gap below which every pair is a candidate [length]
  Periodicity3 box{};  // periodic axes and their periods
  // Per-pair widening (PHYSICS.md §2, M3), as NeighbourSearchSettings: with time_step > 0 the
  // pair (i, j) is a candidate when
  //     h < alert + Δt·max(0, −u_n) + extension[i] + extension[j],
  // u_n = (v_j − v_i)·n the normal velocity of the pair when find() runs, extension[b] ≥ 0 per
  // body index [length] (empty: 0). time_step = 0 and no extension: one alert for every pair.
  double time_step = 0.0;
  std::span<const double> extension{};
};

class NeighbourSearch3 {
 public:
  // Fills `out` with every candidate pair, sorted by (i, j) lexicographically (sphere pairs and
  // plane pairs interleaved by index, as in 2D): a function of the positions and velocities
  // alone, which keeps the step deterministic. Throws std::runtime_error when a periodic period
  // is below twice the reach of a pair (then more than one image could interact).
  void find(const Bodies3& bodies, const NeighbourSearch3Settings& s,
            std::vector<CandidatePair3>& out);

  // After find(), while the positions are unchanged: calls f(b) for every sphere b (a body index)
  // whose cell lies within `radius` of the point x in each axis (a superset of the spheres whose
  // centre is within `radius`, through the periodic seams too; periodic cells each once).
  template <class F>
  void for_each_near(Vec3 x, double radius, F&& f) const;

 private:
  // Scratch reused from step to step (no allocation in steady state).
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> sorted_;  // body indices of the spheres, in cell order
  // The grid of the last find(): cell (cx, cy, cz) is number (cz·ny + cy)·nx + cx.
  int nx_ = 0, ny_ = 0, nz_ = 0;
  Vec3 width_{1.0, 1.0, 1.0}, origin_{};
  bool periodic_x_ = false, periodic_z_ = false;
  double period_x_ = 0.0, period_z_ = 0.0;
};

namespace neighbour_search_3d_detail {

// Cell index along one axis; out-of-range and non-finite coordinates go to the edge cells (the
// conversion must not be undefined).
inline int clamp_cell(double coordinate, double origin, double width, int count) {
  const double c = std::floor((coordinate - origin) / width);
  if (!(c >= 0.0)) return 0;
  if (c >= count - 1) return count - 1;
  return static_cast<int>(c);
}

// Calls g(k) for the cell indices k within `reach` cells of c along one axis, each once: wrapped
// on a periodic axis, cut at the edges otherwise.
template <class G>
void for_axis_cells(int c, int reach, int count, bool periodic, G&& g) {
  if (periodic && 2 * reach + 1 >= count) {
    for (int k = 0; k < count; ++k) g(k);
    return;
  }
  const int first = periodic ? c - reach : std::max(0, c - reach);
  const int last = periodic ? c + reach : std::min(count - 1, c + reach);
  for (int k = first; k <= last; ++k) g(periodic ? (k % count + count) % count : k);
}

// Cells beyond c to visit along an axis of `count` cells `width` wide so that every centre
// within `radius` is covered, plus one (a centre clamped into an edge cell stays covered). A
// NaN radius reaches every cell; the conversion stays defined.
inline int reach_cells(double radius, double width, int count) {
  const double k = std::ceil(radius / width);
  const double m = k >= 0.0 ? std::fmin(k, count) : (k < 0.0 ? 0.0 : count);
  return static_cast<int>(m) + 1;
}

}  // namespace neighbour_search_3d_detail

template <class F>
void NeighbourSearch3::for_each_near(Vec3 x, double radius, F&& f) const {
  namespace d = neighbour_search_3d_detail;
  if (nx_ == 0 || ny_ == 0 || nz_ == 0) return;
  // On a periodic axis a point outside [0, L) is looked up at its image inside.
  if (periodic_x_) x.x -= period_x_ * std::floor(x.x / period_x_);
  if (periodic_z_) x.z -= period_z_ * std::floor(x.z / period_z_);
  const int cx = d::clamp_cell(x.x, origin_.x, width_.x, nx_);
  const int cy = d::clamp_cell(x.y, origin_.y, width_.y, ny_);
  const int cz = d::clamp_cell(x.z, origin_.z, width_.z, nz_);
  const int rx = d::reach_cells(radius, width_.x, nx_);
  const int ry = d::reach_cells(radius, width_.y, ny_);
  const int rz = d::reach_cells(radius, width_.z, nz_);
  d::for_axis_cells(cz, rz, nz_, periodic_z_, [&](int layer) {
    d::for_axis_cells(cy, ry, ny_, false, [&](int row) {
      const auto base = (static_cast<std::size_t>(layer) * static_cast<std::size_t>(ny_) +
                         static_cast<std::size_t>(row)) *
                        static_cast<std::size_t>(nx_);
      d::for_axis_cells(cx, rx, nx_, periodic_x_, [&](int col) {
        const auto c = base + static_cast<std::size_t>(col);
        for (auto e = cell_start_[c]; e < cell_start_[c + 1]; ++e) f(sorted_[e]);
      });
    });
  });
}

}  // namespace compacta
