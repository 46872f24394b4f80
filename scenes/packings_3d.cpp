#include "packings_3d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "periodic.hpp"
#include "rng.hpp"

namespace compacta {
namespace {

// A periodic grid of columns of width ≥ `reach` in x and z: a sphere within `reach` of a vertical
// line lies in the line's column or one of its eight neighbours.
struct ColumnGrid {
  int nx = 1, nz = 1;
  double wx = 0.0, wz = 0.0;
  std::vector<std::vector<int>> lists;  // per column, sphere indices by increasing height

  ColumnGrid(double lx, double lz, double reach, int count) {
    const double cap = std::max(1.0, std::sqrt(static_cast<double>(std::max(count, 1))));
    nx = static_cast<int>(std::clamp(std::floor(lx / reach), 1.0, cap));
    nz = static_cast<int>(std::clamp(std::floor(lz / reach), 1.0, cap));
    wx = lx / nx;
    wz = lz / nz;
    lists.resize(static_cast<std::size_t>(nx) * static_cast<std::size_t>(nz));
  }
  int ix(double x) const { return std::min(nx - 1, static_cast<int>(x / wx)); }
  int iz(double z) const { return std::min(nz - 1, static_cast<int>(z / wz)); }
  std::size_t at(int i, int k) const {
    return static_cast<std::size_t>(((i % nx + nx) % nx) * nz + ((k % nz + nz) % nz));
  }
  // The distinct columns around (i, k).
  int around(int i, int k, std::size_t (&out)[9]) const {
    int n = 0;
    for (int di = -1; di <= 1; ++di) {
      for (int dk = -1; dk <= 1; ++dk) {
        const std::size_t c = at(i + di, k + dk);
        if (std::find(out, out + n, c) == out + n) out[n++] = c;
      }
    }
    return n;
  }
};

// Volume of the sphere (centre at height 0, radius r) below height h: the cap formula.
double sphere_volume_below(double h, double r) {
  if (h <= -r) return 0.0;
  if (h >= r) return 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double a = h + r;  // height of the cap from the bottom
  return std::numbers::pi * a * a * (3.0 * r - a) / 3.0;
}

}  // namespace

Packing3 ballistic_deposit_3d(const Ballistic3Settings& s) {
  const double r = s.radius, rc = s.capture_distance;
  const double lx = s.period_x, lz = s.period_z;
  const double reach = 2.0 * r + rc;
  if (s.count < 0) throw std::invalid_argument("ballistic_deposit_3d: count must be ≥ 0");
  if (!(r > 0.0) || !std::isfinite(r)) {
    throw std::invalid_argument("ballistic_deposit_3d: radius must be positive");
  }
  if (!(rc >= 0.0) || !std::isfinite(rc)) {
    throw std::invalid_argument("ballistic_deposit_3d: capture_distance must be ≥ 0");
  }
  if (!(lx >= 2.0 * reach) || !(lz >= 2.0 * reach) || !std::isfinite(lx) || !std::isfinite(lz)) {
    throw std::invalid_argument(
        "ballistic_deposit_3d: period_x and period_z must be at least 2 (2r + r_capt)");
  }
  ColumnGrid grid(lx, lz, reach, s.count);
  Packing3 p;
  p.period_x = lx;
  p.period_z = lz;
  p.centres.reserve(static_cast<std::size_t>(s.count));
  p.radii.assign(static_cast<std::size_t>(s.count), r);
  Rng rng(s.seed);
  for (int k = 0; k < s.count; ++k) {
    const double x = rng.uniform(0.0, lx);
    const double z = rng.uniform(0.0, lz);
    double y_capture = r + rc;  // the floor's capture height
    int capturer = -1;
    std::size_t cols[9];
    const int n = grid.around(grid.ix(x), grid.iz(z), cols);
    for (int c = 0; c < n; ++c) {
      const std::vector<int>& list = grid.lists[cols[c]];
      for (auto it = list.rbegin(); it != list.rend(); ++it) {
        const Vec3 q = p.centres[static_cast<std::size_t>(*it)];
        if (q.y + reach <= y_capture) break;  // this one and all below are reached later
        const double dx = min_image(x - q.x, lx), dz = min_image(z - q.z, lz);
        const double d2 = dx * dx + dz * dz;
        if (d2 >= reach * reach) continue;
        const double y = q.y + std::sqrt(reach * reach - d2);
        if (y > y_capture) {
          y_capture = y;
          capturer = *it;
        }
      }
    }
    Vec3 centre{x, y_capture, z};
    if (capturer < 0) {
      centre.y = r;
    } else if (rc > 0.0) {
      const Vec3 q = p.centres[static_cast<std::size_t>(capturer)];
      const Vec3 d{min_image(x - q.x, lx), y_capture - q.y, min_image(z - q.z, lz)};
      centre = q + (2.0 * r / norm(d)) * d;
      centre.x = wrap(centre.x, lx);
      centre.z = wrap(centre.z, lz);
    }
    p.centres.push_back(centre);
    std::vector<int>& list = grid.lists[grid.at(grid.ix(centre.x), grid.iz(centre.z))];
    const auto at = std::upper_bound(list.begin(), list.end(), centre.y, [&](double y, int j) {
      return y < p.centres[static_cast<std::size_t>(j)].y;
    });
    list.insert(at, k);
  }
  return p;
}

Packing3Stats packing_stats_3d(const Packing3& p, double touch_tolerance, double bulk_margin) {
  Packing3Stats st;
  const std::size_t n = p.centres.size();
  st.count = static_cast<int>(n);
  if (n == 0) return st;
  double rmax = 0.0, volume = 0.0;
  st.min_gap = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < n; ++k) {
    const double r = p.radii[k];
    rmax = std::max(rmax, r);
    st.top = std::max(st.top, p.centres[k].y + r);
    volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double floor_gap = p.centres[k].y - r;
    st.min_gap = std::min(st.min_gap, floor_gap);
    if (floor_gap < touch_tolerance) ++st.floor_contacts;
  }
  const double area = p.period_x * p.period_z;
  st.solid_fraction = volume / (area * st.top);
  const double lo = bulk_margin, hi = st.top - bulk_margin;
  if (hi > lo) {
    double inside = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      inside += sphere_volume_below(hi - p.centres[k].y, p.radii[k]) -
                sphere_volume_below(lo - p.centres[k].y, p.radii[k]);
    }
    st.bulk_solid_fraction = inside / (area * (hi - lo));
  } else {
    st.bulk_solid_fraction = std::numeric_limits<double>::quiet_NaN();
  }
  // Pairs: a grid of columns of width ≥ 2 rmax + tolerance, all heights.
  ColumnGrid grid(p.period_x, p.period_z, 2.0 * rmax + touch_tolerance, st.count);
  for (std::size_t k = 0; k < n; ++k) {
    grid.lists[grid.at(grid.ix(p.centres[k].x), grid.iz(p.centres[k].z))].push_back(
        static_cast<int>(k));
  }
  for (std::size_t a = 0; a < n; ++a) {
    std::size_t cols[9];
    const int m = grid.around(grid.ix(p.centres[a].x), grid.iz(p.centres[a].z), cols);
    for (int c = 0; c < m; ++c) {
      for (const int bi : grid.lists[cols[c]]) {
        const auto b = static_cast<std::size_t>(bi);
        if (b <= a) continue;
        const Vec3 d{min_image(p.centres[b].x - p.centres[a].x, p.period_x),
                     p.centres[b].y - p.centres[a].y,
                     min_image(p.centres[b].z - p.centres[a].z, p.period_z)};
        const double reach = p.radii[a] + p.radii[b];
        if (std::abs(d.y) > reach + touch_tolerance) continue;
        const double gap = norm(d) - reach;
        st.min_gap = std::min(st.min_gap, gap);
        if (gap < touch_tolerance) ++st.sphere_contacts;
      }
    }
  }
  st.coordination = 2.0 * st.sphere_contacts / static_cast<double>(n);
  return st;
}

}  // namespace compacta
