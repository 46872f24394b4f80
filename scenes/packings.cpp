#include "packings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "periodic.hpp"
#include "rng.hpp"

namespace compacta {
namespace {

// The distinct columns among c − 1, c, c + 1 of a periodic row of n columns (n ≥ 1).
int neighbour_columns(int c, int n, int (&out)[3]) {
  int count = 0;
  for (int d = -1; d <= 1; ++d) {
    const int k = ((c + d) % n + n) % n;
    if (std::find(out, out + count, k) == out + count) out[count++] = k;
  }
  return count;
}

// Area of the disk (centre at height 0, radius r) below height h: the disk minus the circular
// segment r² acos(h/r) − h √(r² − h²) above the chord.
double disk_area_below(double h, double r) {
  if (h <= -r) return 0.0;
  if (h >= r) return std::numbers::pi * r * r;
  return std::numbers::pi * r * r - (r * r * std::acos(h / r) - h * std::sqrt(r * r - h * h));
}

}  // namespace

Packing ballistic_deposit(const BallisticSettings& s) {
  const double r = s.radius;
  const double L = s.period_x;
  const double rc = s.capture_distance;
  const double reach = 2.0 * r + rc;  // centre distance of capture
  if (s.count < 0) throw std::invalid_argument("ballistic_deposit: count must be ≥ 0");
  if (!(r > 0.0) || !std::isfinite(r)) {
    throw std::invalid_argument("ballistic_deposit: radius must be positive");
  }
  if (!(rc >= 0.0) || !std::isfinite(rc)) {
    throw std::invalid_argument("ballistic_deposit: capture_distance must be ≥ 0");
  }
  if (!(L >= 2.0 * reach) || !std::isfinite(L)) {
    throw std::invalid_argument("ballistic_deposit: period_x must be at least 2 (2r + r_capt)");
  }

  // Columns at least `reach` wide: a disk within `reach` of the falling line lies in the line's
  // column or in one of its two neighbours. Each column lists its disks by increasing height.
  // (At most one column per disk, so a huge box does not allocate a huge table.)
  const int ncol =
      static_cast<int>(std::clamp(std::floor(L / reach), 1.0, std::max(1.0, double(s.count))));
  const double col_width = L / ncol;
  const auto column_of = [&](double x) {
    return std::min(ncol - 1, static_cast<int>(x / col_width));
  };
  std::vector<std::vector<int>> columns(static_cast<std::size_t>(ncol));

  Packing p;
  p.period_x = L;
  p.centres.reserve(static_cast<std::size_t>(s.count));
  p.radii.assign(static_cast<std::size_t>(s.count), r);
  Rng rng(s.seed);
  for (int k = 0; k < s.count; ++k) {
    const double x = rng.uniform(0.0, L);
    // Highest point of the fall where the centre is `reach` from a deposited centre (the upper
    // intersection of the vertical line with the circle of radius `reach` around it), or the
    // floor's capture height r + r_capt.
    double y_capture = r + rc;
    int capturer = -1;
    int cols[3];
    const int ncols = neighbour_columns(column_of(x), ncol, cols);
    for (int c = 0; c < ncols; ++c) {
      const std::vector<int>& list = columns[static_cast<std::size_t>(cols[c])];
      for (auto it = list.rbegin(); it != list.rend(); ++it) {
        const Vec2 q = p.centres[static_cast<std::size_t>(*it)];
        if (q.y + reach <= y_capture) break;  // this one and all below are reached later
        const double dx = min_image(x - q.x, L);
        if (std::abs(dx) >= reach) continue;
        const double y = q.y + std::sqrt(reach * reach - dx * dx);
        if (y > y_capture) {
          y_capture = y;
          capturer = *it;
        }
      }
    }

    // Stick touching the capturer: move by r_capt along the line of centres (or straight down
    // onto the floor). With r_capt = 0 the capture point is already the contact point.
    Vec2 centre{x, y_capture};
    if (capturer < 0) {
      centre.y = r;
    } else if (rc > 0.0) {
      const Vec2 q = p.centres[static_cast<std::size_t>(capturer)];
      const Vec2 d{min_image(x - q.x, L), y_capture - q.y};
      centre = q + (2.0 * r / length(d)) * d;
      centre.x = wrap(centre.x, L);
    }
    p.centres.push_back(centre);

    std::vector<int>& list = columns[static_cast<std::size_t>(column_of(centre.x))];
    const auto at = std::upper_bound(list.begin(), list.end(), centre.y, [&](double y, int j) {
      return y < p.centres[static_cast<std::size_t>(j)].y;
    });
    list.insert(at, k);
  }
  return p;
}

long fractal_block_side(const FractalSettings& s) {
  long side = s.base_block;
  for (int l = 0; l < s.levels; ++l) side *= s.generator_side;
  return side;
}

bool fractal_site_occupied(const FractalSettings& s, long i, long j) {
  const long block = fractal_block_side(s);
  if (i < 0 || j < 0 || i >= block * s.tiles_x || j >= block * s.tiles_y) return false;
  i = i % block / s.base_block;
  j = j % block / s.base_block;
  // Level by level from the finest: a site is empty when, at some level, its sub-block is one of
  // the central (g − 2) × (g − 2) of its g × g parent.
  const long g = s.generator_side;
  for (int l = 0; l < s.levels; ++l) {
    const long a = i % g;
    const long b = j % g;
    if (a > 0 && a < g - 1 && b > 0 && b < g - 1) return false;
    i /= g;
    j /= g;
  }
  return true;
}

double fractal_dimension(const FractalSettings& s) {
  const double g = s.generator_side;
  return std::log(4.0 * (g - 1.0)) / std::log(g);
}

double fractal_coordination_limit(const FractalSettings& s) {
  // Contacts C_k = m C_{k−1} + m b₀ g^(k−1): the m ring sub-blocks touch their two ring
  // neighbours along a full edge of b₀ g^(k−1) disks; C_0 = 2 b₀ (b₀ − 1), N_k = b₀² m^k.
  const double g = s.generator_side;
  const double m = 4.0 * (g - 1.0);
  const double b = s.base_block;
  return 2.0 / b * (2.0 * (b - 1.0) + m / (m - g));
}

Packing fractal_packing(const FractalSettings& s) {
  if (s.levels < 0 || s.generator_side < 3 || s.base_block < 1 || s.tiles_x < 1 || s.tiles_y < 1) {
    throw std::invalid_argument(
        "fractal_packing: need levels ≥ 0, generator_side ≥ 3, base_block ≥ 1, tiles ≥ 1");
  }
  if (!(s.radius > 0.0) || !std::isfinite(s.radius)) {
    throw std::invalid_argument("fractal_packing: radius must be positive");
  }
  // N = tiles · b₀² · m^k; refuse sizes beyond 10⁸ disks before any side overflows.
  const double m = 4.0 * (s.generator_side - 1.0);
  const double n =
      double(s.tiles_x) * s.tiles_y * s.base_block * s.base_block * std::pow(m, s.levels);
  if (n > 1e8 || double(s.base_block) * std::pow(double(s.generator_side), s.levels) > 1e8) {
    throw std::invalid_argument("fractal_packing: more than 10⁸ disks");
  }
  const long block = fractal_block_side(s);
  const long columns = block * s.tiles_x;
  const long rows = block * s.tiles_y;
  if (columns < 3) {
    throw std::invalid_argument("fractal_packing: need at least 3 columns for the periodic seam");
  }
  const double d = 2.0 * s.radius;
  Packing p;
  p.period_x = static_cast<double>(columns) * d;
  p.centres.reserve(static_cast<std::size_t>(n));
  for (long j = 0; j < rows; ++j) {
    for (long i = 0; i < columns; ++i) {
      if (!fractal_site_occupied(s, i, j)) continue;
      p.centres.push_back({(static_cast<double>(i) + 0.5) * d, (static_cast<double>(j) + 0.5) * d});
    }
  }
  p.radii.assign(p.centres.size(), s.radius);
  return p;
}

namespace {

// Calls visit(i, j, gap) for every pair i < j closer than `reach` between centres (minimum
// image in x) using a grid of cells ≥ reach wide and high: O(N) for packings of bounded density.
template <class Visit>
void for_near_pairs(const Packing& p, double reach, Visit&& visit) {
  const std::size_t n = p.centres.size();
  if (n < 2) return;
  const double L = p.period_x;
  double y_min = p.centres[0].y;
  double y_max = y_min;
  for (const Vec2 c : p.centres) {
    y_min = std::min(y_min, c.y);
    y_max = std::max(y_max, c.y);
  }
  // Cells at least `reach` wide and high, at most about N of them (sparse packings get larger
  // cells rather than a huge table).
  const double dn = static_cast<double>(n);
  const int ncx = static_cast<int>(std::clamp(std::floor(L / reach), 1.0, dn));
  const double wx = L / ncx;
  const double rows_max = std::floor(dn / ncx) + 1.0;
  const double wy = std::max(reach, (y_max - y_min) / rows_max);
  const int ncy = static_cast<int>(std::min(std::floor((y_max - y_min) / wy), rows_max)) + 1;
  const auto cx_of = [&](double x) {
    return std::clamp(static_cast<int>(std::floor(x / wx)), 0, ncx - 1);
  };
  const auto cy_of = [&](double y) {
    return std::clamp(static_cast<int>(std::floor((y - y_min) / wy)), 0, ncy - 1);
  };

  // Counting sort of the disks into cells (compressed rows).
  std::vector<int> start(static_cast<std::size_t>(ncx) * static_cast<std::size_t>(ncy) + 1, 0);
  std::vector<int> cell(n);
  std::vector<double> xw(n);
  for (std::size_t i = 0; i < n; ++i) {
    xw[i] = p.centres[i].x - L * std::floor(p.centres[i].x / L);
    cell[i] = cy_of(p.centres[i].y) * ncx + cx_of(xw[i]);
    ++start[static_cast<std::size_t>(cell[i]) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<int> order(n);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      order[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell[i])]++)] =
          static_cast<int>(i);
    }
  }

  for (std::size_t i = 0; i < n; ++i) {
    const int cx = cell[i] % ncx;
    const int cy = cell[i] / ncx;
    int cols[3];
    const int ncols = neighbour_columns(cx, ncx, cols);
    for (int ry = std::max(0, cy - 1); ry <= std::min(ncy - 1, cy + 1); ++ry) {
      for (int c = 0; c < ncols; ++c) {
        const auto k = static_cast<std::size_t>(ry * ncx + cols[c]);
        for (int e = start[k]; e < start[k + 1]; ++e) {
          const auto j = static_cast<std::size_t>(order[static_cast<std::size_t>(e)]);
          if (j <= i) continue;
          const double dx = min_image(xw[j] - xw[i], L);
          const double dy = p.centres[j].y - p.centres[i].y;
          const double dist = std::sqrt(dx * dx + dy * dy);
          if (dist < reach) {
            visit(static_cast<int>(i), static_cast<int>(j), dist - p.radii[i] - p.radii[j]);
          }
        }
      }
    }
  }
}

double max_radius(const Packing& p) {
  double r = 0.0;
  for (const double ri : p.radii) r = std::max(r, ri);
  return r;
}

void check_packing(const Packing& p, double reach, const char* who) {
  if (p.radii.size() != p.centres.size()) {
    throw std::invalid_argument(std::string(who) + ": centres and radii differ in size");
  }
  if (!(p.period_x >= 2.0 * reach) || !std::isfinite(p.period_x)) {
    throw std::invalid_argument(std::string(who) +
                                ": period_x must be at least twice the contact reach");
  }
}

}  // namespace

std::vector<std::pair<int, int>> touching_pairs(const Packing& p, double touch_tolerance) {
  const double reach = 2.0 * max_radius(p) + std::max(0.0, touch_tolerance);
  check_packing(p, reach, "touching_pairs");
  std::vector<std::pair<int, int>> pairs;
  for_near_pairs(p, reach, [&](int i, int j, double gap) {
    if (gap < touch_tolerance) pairs.emplace_back(i, j);
  });
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

PackingStats packing_stats(const Packing& p, double touch_tolerance) {
  PackingStatsSettings s;
  s.touch_tolerance = touch_tolerance;
  return packing_stats(p, s);
}

PackingStats packing_stats(const Packing& p, const PackingStatsSettings& s) {
  const double reach = 2.0 * max_radius(p) + std::max(0.0, s.touch_tolerance);
  check_packing(p, reach, "packing_stats");
  PackingStats st;
  const std::size_t n = p.centres.size();
  st.count = static_cast<int>(n);
  if (n == 0) return st;

  const double L = p.period_x;
  double area = 0.0;
  st.top = -std::numeric_limits<double>::infinity();
  st.min_gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const double r = p.radii[i];
    const double y = p.centres[i].y;
    area += std::numbers::pi * r * r;
    st.top = std::max(st.top, y + r);
    st.min_gap = std::min(st.min_gap, y - r);
    if (y - r < s.touch_tolerance) ++st.floor_contacts;
  }
  st.solid_fraction = area / (L * st.top);

  // Bulk band: exact disk area between the two heights (circular segments).
  st.bulk_lo = s.bulk_margin;
  st.bulk_hi = st.top - s.bulk_margin;
  if (st.bulk_hi > st.bulk_lo) {
    double band_area = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double y = p.centres[i].y;
      band_area +=
          disk_area_below(st.bulk_hi - y, p.radii[i]) - disk_area_below(st.bulk_lo - y, p.radii[i]);
    }
    st.bulk_solid_fraction = band_area / (L * (st.bulk_hi - st.bulk_lo));
  } else {
    st.bulk_solid_fraction = std::numeric_limits<double>::quiet_NaN();
  }

  for_near_pairs(p, reach, [&](int, int, double gap) {
    st.min_gap = std::min(st.min_gap, gap);
    if (gap < s.touch_tolerance) ++st.disk_contacts;
  });
  st.coordination = 2.0 * st.disk_contacts / static_cast<double>(n);
  st.coordination_with_floor =
      (2.0 * st.disk_contacts + st.floor_contacts) / static_cast<double>(n);
  return st;
}

}  // namespace compacta
