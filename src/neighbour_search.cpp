#include "neighbour_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace compacta {

namespace {

// Cell index along one axis; out-of-range and non-finite coordinates go to the edge cells
// (a non-finite state is caught by the caller; the conversion must not be undefined).
int clamp_cell(double coordinate, double origin, double width, int count) {
  const double c = std::floor((coordinate - origin) / width);
  if (!(c >= 0.0)) return 0;
  if (c >= count - 1) return count - 1;
  return static_cast<int>(c);
}

double extension_of(const NeighbourSearchSettings& s, std::uint32_t b) {
  return s.extension.empty() ? 0.0 : s.extension[b];
}

void add_wall_pairs(const Bodies& bodies, const NeighbourSearchSettings& s,
                    std::vector<CandidatePair>& out) {
  for (std::uint32_t w = 0; w < bodies.size(); ++w) {
    if (bodies.is_disk(w)) continue;
    const Vec2 p = bodies.pose[w].x;
    const Vec2 n = bodies.info[w].normal;
    const Vec2 vw = bodies.velocity[w].v;
    const double ew = extension_of(s, w);
    for (const auto d : bodies.disks) {
      const double gap = dot(bodies.pose[d].x - p, n) - bodies.mass[d].radius;
      double limit = s.alert;
      if (s.time_step > 0.0) {
        const double approach = -dot(bodies.velocity[d].v - vw, n);
        limit += s.time_step * std::max(0.0, approach) + ew + extension_of(s, d);
      }
      if (gap < limit) out.push_back({w, d, 0});
    }
  }
}

}  // namespace

void NeighbourSearch::find(const Bodies& bodies, const NeighbourSearchSettings& s,
                           std::vector<CandidatePair>& out) {
  out.clear();
  nx_ = ny_ = 0;
  periodic_ = s.periodic_x;
  const bool per_pair = s.time_step > 0.0;
  const auto& disks = bodies.disks;
  const auto n = static_cast<std::uint32_t>(disks.size());
  if (n > 0) {
    double r_max = 0.0;
    double e_max = 0.0;
    double v_max = 0.0;
    Vec2 lo = bodies.pose[disks[0]].x;
    Vec2 hi = lo;
    for (const auto d : disks) {
      const Vec2 x = bodies.pose[d].x;
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y)};
      r_max = std::max(r_max, bodies.mass[d].radius);
      if (per_pair) {
        e_max = std::max(e_max, extension_of(s, d));
        v_max = std::max(v_max, length(bodies.velocity[d].v));
      }
    }
    // Largest centre distance of a candidate pair: two approach at most 2 v_max.
    const double reach = 2.0 * r_max + s.alert + 2.0 * (e_max + s.time_step * v_max);
    if (s.periodic_x && s.period_x < 2.0 * reach) {
      throw std::runtime_error("periodic box too narrow: L_x must exceed 2 (2 r_max + alert)");
    }
    // Cells at least `reach` wide, and not many more cells than disks (sparse gases).
    double width = reach;
    const double span_x = s.periodic_x ? s.period_x : hi.x - lo.x + reach;
    const double span_y = hi.y - lo.y + reach;
    const double max_cells = 2.0 * n + 64.0;
    if ((span_x / width) * (span_y / width) > max_cells) {
      width = std::sqrt(span_x * span_y / max_cells);
    }
    const int nx = std::max(1, static_cast<int>(std::floor(span_x / width)));
    const int ny = std::max(1, static_cast<int>(std::floor(span_y / width)));
    const double wx = span_x / nx;
    const double wy = span_y / ny;
    const double ox = s.periodic_x ? 0.0 : lo.x;
    nx_ = nx;
    ny_ = ny;
    wx_ = wx;
    wy_ = wy;
    ox_ = ox;
    oy_ = lo.y;

    // Counting sort of the disks by cell: counts, running ends, then filled from the back so
    // that each cell lists its disks in ascending order and cell_start_[c] ends as its start.
    const auto cells = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    cell_start_.assign(cells + 1, 0);
    cell_of_.resize(n);
    sorted_.resize(n);
    for (std::uint32_t k = 0; k < n; ++k) {
      const Vec2 x = bodies.pose[disks[k]].x;
      const int cx = clamp_cell(x.x, ox, wx, nx);
      const int cy = clamp_cell(x.y, lo.y, wy, ny);
      cell_of_[k] = static_cast<std::uint32_t>(cy * nx + cx);
      ++cell_start_[cell_of_[k]];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    for (std::uint32_t k = n; k-- > 0;) sorted_[--cell_start_[cell_of_[k]]] = disks[k];

    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t i = disks[k];
      const Vec2 xi = bodies.pose[i].x;
      const Vec2 vi = bodies.velocity[i].v;
      const double ri = bodies.mass[i].radius;
      const double ei = extension_of(s, i);
      const int cx = static_cast<int>(cell_of_[k] % static_cast<std::uint32_t>(nx));
      const int cy = static_cast<int>(cell_of_[k] / static_cast<std::uint32_t>(nx));
      // Neighbouring cell columns, each once even when the periodic grid has fewer than 3.
      int columns[3];
      int ncol = 0;
      for (int dx = -1; dx <= 1; ++dx) {
        int c = cx + dx;
        if (s.periodic_x) {
          c = (c + nx) % nx;
        } else if (c < 0 || c >= nx) {
          continue;
        }
        if (std::find(columns, columns + ncol, c) == columns + ncol) columns[ncol++] = c;
      }
      const auto first = out.size();
      for (int cyy = std::max(0, cy - 1); cyy <= std::min(ny - 1, cy + 1); ++cyy) {
        for (int col = 0; col < ncol; ++col) {
          const auto cell = static_cast<std::size_t>(cyy * nx + columns[col]);
          for (auto e = cell_start_[cell]; e < cell_start_[cell + 1]; ++e) {
            const std::uint32_t j = sorted_[e];
            if (j <= i) continue;
            const Vec2 xj = bodies.pose[j].x;
            double shift = 0.0;
            double dx = xj.x - xi.x;
            if (s.periodic_x) {
              shift = -s.period_x * std::round(dx / s.period_x);
              dx += shift;
            }
            const double dy = xj.y - xi.y;
            const double d2 = dx * dx + dy * dy;
            double limit = ri + bodies.mass[j].radius + s.alert;
            if (per_pair) {
              // Cheap bound first (|u_n| ≤ |v_j − v_i| ≤ |Δv_x| + |Δv_y|, no square root),
              // then the normal approach speed.
              limit += ei + extension_of(s, j);
              const Vec2 dv = bodies.velocity[j].v - vi;
              const double bound = limit + s.time_step * (std::abs(dv.x) + std::abs(dv.y));
              if (!(d2 < bound * bound)) continue;
              const double dist = std::sqrt(d2);
              const double approach = dist > 0.0 ? -(dv.x * dx + dv.y * dy) / dist : 0.0;
              if (!(dist < limit + s.time_step * std::max(0.0, approach))) continue;
            } else if (!(d2 < limit * limit)) {
              continue;
            }
            const auto image = static_cast<std::int32_t>(shift == 0.0 ? 0 : (shift > 0 ? 1 : -1));
            out.push_back({i, j, image});
          }
        }
      }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                [](const CandidatePair& a, const CandidatePair& b) { return a.j < b.j; });
    }
  }
  // Disk pairs are sorted by (i, j) already, and so are the wall pairs appended after them.
  const auto disk_pairs = static_cast<std::ptrdiff_t>(out.size());
  add_wall_pairs(bodies, s, out);
  std::inplace_merge(out.begin(), out.begin() + disk_pairs, out.end(),
                     [](const CandidatePair& a, const CandidatePair& b) {
                       return a.i != b.i ? a.i < b.i : a.j < b.j;
                     });
}

}  // namespace compacta
