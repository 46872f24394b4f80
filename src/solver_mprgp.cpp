#include "solver_mprgp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace compacta {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Γ of the proportioning test ‖β‖ ≤ Γ‖φ‖ (Dostál 2009 takes Γ = 1).
constexpr double kGamma = 1.0;

double inner(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += a[k] * b[k];
  return s;
}

// The largest α ≥ 0 with lo ≤ x − α d ≤ hi.
double feasible_step(const std::vector<double>& x, const std::vector<double>& d,
                     const std::vector<double>& lo, const std::vector<double>& hi) {
  double a = kInf;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (d[k] > 0.0) {
      a = std::min(a, std::max(0.0, x[k] - lo[k]) / d[k]);
    } else if (d[k] < 0.0 && hi[k] < kInf) {
      a = std::min(a, std::max(0.0, hi[k] - x[k]) / -d[k]);
    }
  }
  return a;
}

// The Gershgorin bound of the largest eigenvalue of the scaled Delassus matrix
// D^(−1/2) W D^(−1/2): with b_k = M^(−1/2) J_kᵀ / √W_kk the columns, |Ŵ_kl| ≤ Σ_d |b_kd||b_ld|,
// so every row sum is at most Σ_d |b_kd| S_d with S_d = Σ_l |b_ld| over the rows l that move
// degree of freedom d.
double gershgorin_bound(std::span<const SolverRow> rows, std::span<const BodyMass> mass,
                        const std::vector<double>& inv_d, std::vector<BodyVelocity>& sums) {
  std::fill(sums.begin(), sums.end(), BodyVelocity{});
  // |b_kd| of row c, component k (n, t, r) and body side s (0: i, 1: j), dof (x, y, w).
  const auto entries = [&](const SolverRow& c, std::size_t row, auto&& visit) {
    const Vec2 n = c.n;
    const Vec2 t = perp(n);
    const BodyMass& mi = mass[c.i];
    const BodyMass& mj = mass[c.j];
    const double sn = std::sqrt(inv_d[3 * row]);
    const double st = std::sqrt(inv_d[3 * row + 1]);
    const double sr = std::sqrt(inv_d[3 * row + 2]);
    const double ix = std::sqrt(mi.inv_mass.x), iy = std::sqrt(mi.inv_mass.y);
    const double iw = std::sqrt(mi.inv_inertia);
    const double jx = std::sqrt(mj.inv_mass.x), jy = std::sqrt(mj.inv_mass.y);
    const double jw = std::sqrt(mj.inv_inertia);
    // normal row
    visit(0, c.i, sn * ix * std::abs(n.x), sn * iy * std::abs(n.y), 0.0);
    visit(0, c.j, sn * jx * std::abs(n.x), sn * jy * std::abs(n.y), 0.0);
    // tangential row
    visit(1, c.i, st * ix * std::abs(t.x), st * iy * std::abs(t.y), st * iw * mi.radius);
    visit(1, c.j, st * jx * std::abs(t.x), st * jy * std::abs(t.y), st * jw * mj.radius);
    // rolling row
    visit(2, c.i, 0.0, 0.0, sr * iw);
    visit(2, c.j, 0.0, 0.0, sr * jw);
  };
  for (std::size_t c = 0; c < rows.size(); ++c) {
    entries(rows[c], c, [&](int, std::uint32_t b, double ax, double ay, double aw) {
      sums[b].v.x += ax;
      sums[b].v.y += ay;
      sums[b].w += aw;
    });
  }
  double bound = 0.0;
  for (std::size_t c = 0; c < rows.size(); ++c) {
    double row_sum[3] = {0.0, 0.0, 0.0};
    entries(rows[c], c, [&](int k, std::uint32_t b, double ax, double ay, double aw) {
      row_sum[k] += ax * sums[b].v.x + ay * sums[b].v.y + aw * sums[b].w;
    });
    bound = std::max({bound, row_sum[0], row_sum[1], row_sum[2]});
  }
  return bound;
}

}  // namespace

void Mprgp::product(std::span<const SolverRow> rows, std::span<const BodyMass> mass,
                    const std::vector<double>& d, std::vector<double>& q,
                    std::vector<BodyVelocity>& body) {
  std::fill(body.begin(), body.end(), BodyVelocity{});
  for (std::size_t c = 0; c < rows.size(); ++c) {
    const SolverRow& r = rows[c];
    apply_impulse<true>(r, body[r.i], body[r.j], mass[r.i], mass[r.j], d[3 * c], d[3 * c + 1],
                        d[3 * c + 2]);
  }
  for (std::size_t c = 0; c < rows.size(); ++c) {
    const SolverRow& r = rows[c];
    const BodyVelocity& bi = body[r.i];
    const BodyVelocity& bj = body[r.j];
    const Vec2 dv = bj.v - bi.v;
    q[3 * c] = dot(dv, r.n);
    q[3 * c + 1] = dot(dv, perp(r.n)) - mass[r.j].radius * bj.w - mass[r.i].radius * bi.w;
    q[3 * c + 2] = bj.w - bi.w;
  }
}

void Mprgp::gradient(std::span<const SolverRow> rows, std::span<const BodyVelocity> vel,
                     std::span<const BodyMass> mass) {
  for (std::size_t c = 0; c < rows.size(); ++c) {
    const SolverRow& r = rows[c];
    const BodyVelocity& bi = vel[r.i];
    const BodyVelocity& bj = vel[r.j];
    const Vec2 dv = bj.v - bi.v;
    g_[3 * c] = dot(dv, r.n) - r.target / r.inv_wnn;
    g_[3 * c + 1] = dot(dv, perp(r.n)) - mass[r.j].radius * bj.w - mass[r.i].radius * bi.w;
    g_[3 * c + 2] = bj.w - bi.w;
  }
}

double Mprgp::split_gradient() {
  double phi = 0.0, beta = 0.0, measure = 0.0;
  for (std::size_t k = 0; k < x_.size(); ++k) {
    double f = 0.0, b = 0.0;
    if (lo_[k] == hi_[k]) {
      // a fixed row (no bound to slide within): neither free nor able to move
    } else if (x_[k] <= lo_[k]) {
      b = std::min(g_[k], 0.0);
    } else if (x_[k] >= hi_[k]) {
      b = std::max(g_[k], 0.0);
    } else {
      f = g_[k];
    }
    phi_[k] = f;
    beta_[k] = b;
    phi += f * f * inv_d_[k];
    beta += b * b * inv_d_[k];
    measure += std::abs(f + b) * inv_d_[k] * weight_[k];
  }
  phi_norm_ = phi;
  beta_norm_ = beta;
  return measure;
}

void Mprgp::move_velocities(std::span<BodyVelocity> vel, double s,
                            const std::vector<BodyVelocity>& body) const {
  for (std::size_t b = 0; b < vel.size(); ++b) {
    vel[b].v += s * body[b].v;
    vel[b].w += s * body[b].w;
  }
}

MprgpStats Mprgp::solve(std::span<SolverRow> rows, std::span<const FrozenBounds> bounds,
                        std::span<BodyVelocity> vel, std::span<const BodyMass> mass,
                        double tolerance, int max_products) {
  MprgpStats stats;
  const std::size_t m = rows.size(), n = 3 * m;
  for (auto* v : {&x_, &lo_, &hi_, &inv_d_, &weight_, &g_, &phi_, &beta_, &p_, &ap_, &step_}) {
    v->assign(n, 0.0);
  }
  body_.assign(vel.size(), BodyVelocity{});
  body_step_.assign(vel.size(), BodyVelocity{});
  as_.assign(n, 0.0);
  bool moved = false;
  for (std::size_t c = 0; c < m; ++c) {
    const SolverRow& r = rows[c];
    const double diag[3] = {1.0 / r.inv_wnn, r.w_tt, r.w_rr};
    const double lo[3] = {-r.cohesion_impulse, -bounds[c].t, -bounds[c].r};
    const double hi[3] = {kInf, bounds[c].t, bounds[c].r};
    const double p[3] = {r.pn, r.pt, r.pr};
    for (std::size_t k = 0; k < 3; ++k) {
      const std::size_t i = 3 * c + k;
      const bool fixed = !(diag[k] > 0.0);
      inv_d_[i] = fixed ? 0.0 : 1.0 / diag[k];
      lo_[i] = fixed ? 0.0 : lo[k];
      hi_[i] = fixed ? 0.0 : hi[k];
      x_[i] = std::clamp(p[k], lo_[i], hi_[i]);
      step_[i] = x_[i] - p[k];
      moved |= step_[i] != 0.0;
    }
    weight_[3 * c] = weight_[3 * c + 1] = 1.0;
    weight_[3 * c + 2] = mass[r.j].radius > 0.0 ? 1.0 / mass[r.j].radius : 0.0;
  }
  if (moved) {  // the start moved into the box: the velocities follow
    product(rows, mass, step_, ap_, body_);
    move_velocities(vel, 1.0, body_);
  }
  const double alpha_bar = 1.9 / std::max(gershgorin_bound(rows, mass, inv_d_, body_), 1e-300);
  gradient(rows, vel, mass);
  double measure = split_gradient();
  for (std::size_t k = 0; k < n; ++k) p_[k] = phi_[k] * inv_d_[k];
  // x ← x − a d, u ← u − a M⁻¹Jᵀd, g ← g − a W d (body_ and ap_ hold the images of d).
  const auto advance = [&](const std::vector<double>& d, const std::vector<double>& ad,
                           const std::vector<BodyVelocity>& body, double a) {
    for (std::size_t k = 0; k < n; ++k) {
      x_[k] = std::clamp(x_[k] - a * d[k], lo_[k], hi_[k]);
      g_[k] -= a * ad[k];
    }
    move_velocities(vel, -a, body);
  };
  while (measure > tolerance && stats.products < max_products) {
    if (beta_norm_ <= kGamma * kGamma * phi_norm_) {
      product(rows, mass, p_, ap_, body_);
      ++stats.products;
      const double pap = inner(p_, ap_);
      if (!(pap > 0.0)) break;  // no curvature along p: nothing left that CG can do
      const double acg = inner(g_, p_) / pap;
      const double af = feasible_step(x_, p_, lo_, hi_);
      if (acg <= af) {
        // conjugate gradient step
        advance(p_, ap_, body_, acg);
        measure = split_gradient();
        double gamma = 0.0;
        for (std::size_t k = 0; k < n; ++k) gamma += phi_[k] * inv_d_[k] * ap_[k];
        gamma /= pap;
        for (std::size_t k = 0; k < n; ++k) p_[k] = phi_[k] * inv_d_[k] - gamma * p_[k];
        continue;
      }
      // expansion step, CG would leave the box: the projected CG step P(x − α_cg p) where it
      // lowers the objective (it can bring many rows to their bounds at once), else the
      // feasible step to the first bound and a projected gradient step of length ᾱ
      for (std::size_t k = 0; k < n; ++k) {
        step_[k] = std::clamp(x_[k] - acg * p_[k], lo_[k], hi_[k]) - x_[k];
      }
      product(rows, mass, step_, as_, body_step_);
      ++stats.products;
      if (inner(step_, g_) + 0.5 * inner(step_, as_) < 0.0) {
        advance(step_, as_, body_step_, -1.0);
      } else {
        advance(p_, ap_, body_, af);
        split_gradient();
        for (std::size_t k = 0; k < n; ++k) {
          step_[k] = std::clamp(x_[k] - alpha_bar * phi_[k] * inv_d_[k], lo_[k], hi_[k]) - x_[k];
        }
        product(rows, mass, step_, as_, body_step_);
        ++stats.products;
        advance(step_, as_, body_step_, -1.0);
      }
    } else {
      // proportioning step along the chopped gradient
      for (std::size_t k = 0; k < n; ++k) p_[k] = beta_[k] * inv_d_[k];
      product(rows, mass, p_, ap_, body_);
      ++stats.products;
      const double pap = inner(p_, ap_);
      const double a = pap > 0.0 ? std::min(inner(g_, p_) / pap, feasible_step(x_, p_, lo_, hi_))
                                 : feasible_step(x_, p_, lo_, hi_);
      if (!(a < kInf)) break;
      advance(p_, ap_, body_, a);
    }
    measure = split_gradient();
    for (std::size_t k = 0; k < n; ++k) p_[k] = phi_[k] * inv_d_[k];
  }
  stats.converged = measure <= tolerance;
  stats.residual = measure;
  for (std::size_t c = 0; c < m; ++c) {
    rows[c].pn = x_[3 * c];
    rows[c].pt = x_[3 * c + 1];
    rows[c].pr = x_[3 * c + 2];
  }
  return stats;
}

}  // namespace compacta
