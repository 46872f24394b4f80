#include "neighbour_search_3d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace compacta {

namespace {

namespace d = neighbour_search_3d_detail;

double extension_of(const NeighbourSearch3Settings& s, std::uint32_t b) {
  return s.extension.empty() ? 0.0 : s.extension[b];
}

// Cells along one axis: span/width rounded down, at least 1 and at most `cap` (a NaN ratio
// gives 1: the conversion must stay defined).
int cell_count(double span, double width, double cap) {
  const double k = std::floor(span / width);
  if (!(k >= 1.0)) return 1;
  return static_cast<int>(std::fmin(k, cap));
}

// The shift of the minimum image along a periodic axis of period L: dx becomes dx − k L, the
// image of j that interacts is −k (reported as its sign, as in 2D; positions wrapped into
// [0, L) give k ∈ {−1, 0, 1}, and a NaN gives 0 without an undefined conversion).
std::int16_t minimum_image(double& dx, double period) {
  const double k = std::round(dx / period);
  if (!(std::abs(k) > 0.0)) return 0;
  dx -= k * period;
  return static_cast<std::int16_t>(k > 0.0 ? -1 : 1);
}

// Plane pairs (fixed planes and the piston): every non-sphere body is a plane, i = the plane.
// Appended sorted by (plane, sphere).
void add_plane_pairs(const Bodies3& bodies, const NeighbourSearch3Settings& s,
                     std::vector<CandidatePair3>& out) {
  for (std::uint32_t p = 0; p < bodies.size(); ++p) {
    if (bodies.is_sphere(p)) continue;
    const Vec3 point = bodies.pose[p].x;
    const Vec3 n = bodies.info[p].normal;
    const Vec3 vp = bodies.velocity[p].v;
    const double ep = extension_of(s, p);
    for (const auto b : bodies.spheres) {
      const double gap = dot(bodies.pose[b].x - point, n) - bodies.mass[b].radius;
      double limit = s.alert;
      if (s.time_step > 0.0) {
        const double approach = -dot(bodies.velocity[b].v - vp, n);
        limit += s.time_step * std::max(0.0, approach) + ep + extension_of(s, b);
      }
      if (gap < limit) out.push_back({p, b, 0, 0});
    }
  }
}

}  // namespace

void NeighbourSearch3::find(const Bodies3& bodies, const NeighbourSearch3Settings& s,
                            std::vector<CandidatePair3>& out) {
  out.clear();
  nx_ = ny_ = nz_ = 0;
  periodic_x_ = s.box.x;
  periodic_z_ = s.box.z;
  period_x_ = s.box.period_x;
  period_z_ = s.box.period_z;
  const bool per_pair = s.time_step > 0.0;
  const auto& spheres = bodies.spheres;
  const auto n = static_cast<std::uint32_t>(spheres.size());
  if (n > 0) {
    double r_max = 0.0;
    double e_max = 0.0;
    double v_max = 0.0;
    // Bounding box of the finite centres (a non-finite one is clamped into an edge cell).
    Vec3 lo{}, hi{};
    bool any_finite = false;
    for (const auto b : spheres) {
      const Vec3 x = bodies.pose[b].x;
      if (std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z)) {
        if (!any_finite) lo = hi = x;
        any_finite = true;
        lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
        hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
      }
      r_max = std::max(r_max, bodies.mass[b].radius);
      if (per_pair) {
        e_max = std::max(e_max, extension_of(s, b));
        v_max = std::max(v_max, norm(bodies.velocity[b].v));
      }
    }
    // Largest centre distance of a candidate pair: two approach at most 2 v_max.
    const double reach = 2.0 * r_max + s.alert + 2.0 * (e_max + s.time_step * v_max);
    if ((s.box.x && !(s.box.period_x >= 2.0 * reach)) ||
        (s.box.z && !(s.box.period_z >= 2.0 * reach))) {
      throw std::runtime_error(
          "periodic box too narrow: L_x and L_z must exceed 2 (2 r_max + alert)");
    }
    // Cells at least `reach` wide, and not many more cells than spheres (sparse gases).
    double width = reach;
    const Vec3 span{s.box.x ? s.box.period_x : hi.x - lo.x + reach, hi.y - lo.y + reach,
                    s.box.z ? s.box.period_z : hi.z - lo.z + reach};
    const double max_cells = 2.0 * n + 64.0;
    if ((span.x / width) * (span.y / width) * (span.z / width) > max_cells) {
      width = std::cbrt(span.x * span.y * span.z / max_cells);
    }
    if (!(width > 0.0)) width = std::numeric_limits<double>::infinity();  // one cell
    const int nx = cell_count(span.x, width, max_cells);
    const int ny = cell_count(span.y, width, max_cells);
    const int nz = cell_count(span.z, width, max_cells);
    nx_ = nx;
    ny_ = ny;
    nz_ = nz;
    width_ = {span.x / nx, span.y / ny, span.z / nz};
    origin_ = {s.box.x ? 0.0 : lo.x, lo.y, s.box.z ? 0.0 : lo.z};

    // Counting sort of the spheres by cell: counts, running ends, then filled from the back so
    // that each cell lists its spheres in ascending order and cell_start_[c] ends as its start.
    const auto cell_index = [&](int cx, int cy, int cz) {
      return (static_cast<std::size_t>(cz) * static_cast<std::size_t>(ny) +
              static_cast<std::size_t>(cy)) *
                 static_cast<std::size_t>(nx) +
             static_cast<std::size_t>(cx);
    };
    const auto cells =
        static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nz);
    cell_start_.assign(cells + 1, 0);
    cell_of_.resize(n);
    sorted_.resize(n);
    for (std::uint32_t k = 0; k < n; ++k) {
      const Vec3 x = bodies.pose[spheres[k]].x;
      cell_of_[k] = static_cast<std::uint32_t>(cell_index(
          d::clamp_cell(x.x, origin_.x, width_.x, nx), d::clamp_cell(x.y, origin_.y, width_.y, ny),
          d::clamp_cell(x.z, origin_.z, width_.z, nz)));
      ++cell_start_[cell_of_[k]];
    }
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    for (std::uint32_t k = n; k-- > 0;) sorted_[--cell_start_[cell_of_[k]]] = spheres[k];

    for (std::uint32_t k = 0; k < n; ++k) {
      const std::uint32_t i = spheres[k];
      const Vec3 xi = bodies.pose[i].x;
      const Vec3 vi = bodies.velocity[i].v;
      const double ri = bodies.mass[i].radius;
      const double ei = extension_of(s, i);
      const auto nxu = static_cast<std::uint32_t>(nx);
      const auto nyu = static_cast<std::uint32_t>(ny);
      const int cx = static_cast<int>(cell_of_[k] % nxu);
      const int cy = static_cast<int>(cell_of_[k] / nxu % nyu);
      const int cz = static_cast<int>(cell_of_[k] / nxu / nyu);
      const auto visit = [&](std::size_t cell) {
        for (auto e = cell_start_[cell]; e < cell_start_[cell + 1]; ++e) {
          const std::uint32_t j = sorted_[e];
          if (j <= i) continue;
          Vec3 dx = bodies.pose[j].x - xi;
          const std::int16_t image_x = s.box.x ? minimum_image(dx.x, s.box.period_x) : 0;
          const std::int16_t image_z = s.box.z ? minimum_image(dx.z, s.box.period_z) : 0;
          const double d2 = dot(dx, dx);
          double limit = ri + bodies.mass[j].radius + s.alert;
          if (per_pair) {
            // Cheap bound first (|u_n| ≤ |Δv| ≤ |Δv_x| + |Δv_y| + |Δv_z|, no square root),
            // then the normal approach speed.
            limit += ei + extension_of(s, j);
            const Vec3 dv = bodies.velocity[j].v - vi;
            const double bound =
                limit + s.time_step * (std::abs(dv.x) + std::abs(dv.y) + std::abs(dv.z));
            if (!(d2 < bound * bound)) continue;
            const double dist = std::sqrt(d2);
            const double approach = dist > 0.0 ? -dot(dv, dx) / dist : 0.0;
            if (!(dist < limit + s.time_step * std::max(0.0, approach))) continue;
          } else if (!(d2 < limit * limit)) {
            continue;
          }
          out.push_back({i, j, image_x, image_z});
        }
      };
      // The 3×3×3 neighbouring cells, each once even when a periodic axis has fewer than 3.
      const auto first = out.size();
      d::for_axis_cells(cz, 1, nz, s.box.z, [&](int z) {
        d::for_axis_cells(cy, 1, ny, false, [&](int y) {
          d::for_axis_cells(cx, 1, nx, s.box.x, [&](int x) { visit(cell_index(x, y, z)); });
        });
      });
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                [](const CandidatePair3& a, const CandidatePair3& b) { return a.j < b.j; });
    }
  }
  // Sphere pairs are sorted by (i, j) already, and so are the plane pairs appended after them.
  const auto sphere_pairs = static_cast<std::ptrdiff_t>(out.size());
  add_plane_pairs(bodies, s, out);
  std::inplace_merge(out.begin(), out.begin() + sphere_pairs, out.end(),
                     [](const CandidatePair3& a, const CandidatePair3& b) {
                       return a.i != b.i ? a.i < b.i : a.j < b.j;
                     });
}

}  // namespace compacta
