#include "solver_anderson.hpp"

#include <algorithm>
#include <cmath>

namespace compacta {

namespace {

// The state vector of row k: (P_n, P_t, P_r / r_j); the torque scaled as in the sums (M11).
void read_impulses(std::span<const SolverRow> rows, std::span<const BodyMass> mass,
                   std::vector<double>& x) {
  x.resize(3 * rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    x[3 * k] = rows[k].pn;
    x[3 * k + 1] = rows[k].pt;
    x[3 * k + 2] = rows[k].pr / mass[rows[k].j].radius;
  }
}

// Solves the depth × depth system G γ = b (G symmetric positive semi-definite) by Gaussian
// elimination with partial pivoting on G + δ I, δ a small multiple of its trace (the columns
// of ΔF become nearly dependent as the iterates converge).
bool solve_small(std::vector<double>& g, std::vector<double>& b, int n) {
  double trace = 0.0;
  for (int k = 0; k < n; ++k) trace += g[static_cast<std::size_t>(k * n + k)];
  if (!(trace > 0.0) || !std::isfinite(trace)) return false;
  for (int k = 0; k < n; ++k) g[static_cast<std::size_t>(k * n + k)] += 1e-10 * trace;
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int r = c + 1; r < n; ++r) {
      if (std::abs(g[static_cast<std::size_t>(r * n + c)]) >
          std::abs(g[static_cast<std::size_t>(p * n + c)]))
        p = r;
    }
    if (g[static_cast<std::size_t>(p * n + c)] == 0.0) return false;
    if (p != c) {
      for (int k = 0; k < n; ++k)
        std::swap(g[static_cast<std::size_t>(c * n + k)], g[static_cast<std::size_t>(p * n + k)]);
      std::swap(b[static_cast<std::size_t>(c)], b[static_cast<std::size_t>(p)]);
    }
    for (int r = c + 1; r < n; ++r) {
      const double f =
          g[static_cast<std::size_t>(r * n + c)] / g[static_cast<std::size_t>(c * n + c)];
      for (int k = c; k < n; ++k)
        g[static_cast<std::size_t>(r * n + k)] -= f * g[static_cast<std::size_t>(c * n + k)];
      b[static_cast<std::size_t>(r)] -= f * b[static_cast<std::size_t>(c)];
    }
  }
  for (int r = n - 1; r >= 0; --r) {
    double v = b[static_cast<std::size_t>(r)];
    for (int k = r + 1; k < n; ++k)
      v -= g[static_cast<std::size_t>(r * n + k)] * b[static_cast<std::size_t>(k)];
    b[static_cast<std::size_t>(r)] = v / g[static_cast<std::size_t>(r * n + r)];
    if (!std::isfinite(b[static_cast<std::size_t>(r)])) return false;
  }
  return true;
}

}  // namespace

void Anderson::begin(std::size_t rows, std::size_t bodies, int depth) {
  depth_ = std::max(1, depth);
  n_ = 3 * rows;
  dg_.resize(static_cast<std::size_t>(depth_) * n_);
  df_.resize(static_cast<std::size_t>(depth_) * n_);
  gram_.assign(static_cast<std::size_t>(depth_ * depth_), 0.0);
  saved_vel_.resize(bodies);
  restarts_ = 0;
  restart();
  x_.clear();
}

void Anderson::restart() {
  columns_ = 0;
  next_ = 0;
  have_prev_ = false;
  mixed_input_ = false;
}

bool Anderson::accept(std::span<SolverRow> rows, std::span<BodyVelocity> vel, double change) {
  if (mixed_input_ && change > last_change_) {
    // The mixed point did worse than the plain sweep before it: back to that sweep's result.
    for (std::size_t k = 0; k < rows.size(); ++k) {
      rows[k].pn = saved_p_[3 * k];
      rows[k].pt = saved_p_[3 * k + 1];
      rows[k].pr = saved_p_[3 * k + 2];
    }
    std::copy(saved_vel_.begin(), saved_vel_.end(), vel.begin());
    ++restarts_;
    restart();
    x_.clear();
    return false;
  }
  last_change_ = change;
  mixed_input_ = false;
  return true;
}

bool Anderson::mix(std::span<SolverRow> rows, std::span<BodyVelocity> vel,
                   std::span<const BodyMass> mass) {
  // g = G(x) is in the rows; x is the input of that sweep (x_ is empty after a restart).
  std::vector<double>& g = scratch_g_;
  read_impulses(rows, mass, g);
  if (x_.size() != n_) {
    // No input known: this sweep's output is the next input, with no history yet.
    x_ = g;
    have_prev_ = false;
    return false;
  }
  std::vector<double>& f = scratch_f_;
  f.resize(n_);
  for (std::size_t k = 0; k < n_; ++k) f[k] = g[k] - x_[k];
  bool mixed = false;
  if (have_prev_) {
    // New column: ΔF = f − f_prev, ΔG = g − g_prev, and its Gram entries.
    const std::size_t c = static_cast<std::size_t>(next_);
    double* dfc = &df_[c * n_];
    double* dgc = &dg_[c * n_];
    for (std::size_t k = 0; k < n_; ++k) {
      dfc[k] = f[k] - f_prev_[k];
      dgc[k] = g[k] - g_prev_[k];
    }
    columns_ = std::min(columns_ + 1, depth_);
    next_ = (next_ + 1) % depth_;
    for (int o = 0; o < columns_; ++o) {
      const double* dfo = &df_[static_cast<std::size_t>(o) * n_];
      double s = 0.0;
      for (std::size_t k = 0; k < n_; ++k) s += dfc[k] * dfo[k];
      gram_[c * static_cast<std::size_t>(depth_) + static_cast<std::size_t>(o)] = s;
      gram_[static_cast<std::size_t>(o) * static_cast<std::size_t>(depth_) + c] = s;
    }
    // γ from the normal equations of the columns in use.
    const int m = columns_;
    std::vector<double>& gm = scratch_gm_;
    std::vector<double>& b = scratch_b_;
    gm.resize(static_cast<std::size_t>(m * m));
    b.resize(static_cast<std::size_t>(m));
    for (int a = 0; a < m; ++a) {
      for (int d = 0; d < m; ++d)
        gm[static_cast<std::size_t>(a * m + d)] = gram_[static_cast<std::size_t>(a * depth_ + d)];
      const double* dfa = &df_[static_cast<std::size_t>(a) * n_];
      double s = 0.0;
      for (std::size_t k = 0; k < n_; ++k) s += dfa[k] * f[k];
      b[static_cast<std::size_t>(a)] = s;
    }
    if (solve_small(gm, b, m)) {
      // Keep the plain result, then move the rows to x_e = g − ΔG γ projected on their bounds.
      saved_p_.resize(n_);
      for (std::size_t k = 0; k < rows.size(); ++k) {
        saved_p_[3 * k] = rows[k].pn;
        saved_p_[3 * k + 1] = rows[k].pt;
        saved_p_[3 * k + 2] = rows[k].pr;
      }
      std::copy(vel.begin(), vel.end(), saved_vel_.begin());
      for (std::size_t r = 0; r < rows.size(); ++r) {
        SolverRow& row = rows[r];
        double xe[3] = {g[3 * r], g[3 * r + 1], g[3 * r + 2]};
        for (int a = 0; a < m; ++a) {
          const double* dga = &dg_[static_cast<std::size_t>(a) * n_ + 3 * r];
          const double ga = b[static_cast<std::size_t>(a)];
          xe[0] -= ga * dga[0];
          xe[1] -= ga * dga[1];
          xe[2] -= ga * dga[2];
        }
        const double rj = mass[row.j].radius;
        const double pn = std::max(xe[0], -row.cohesion_impulse);
        const double phat = pn + row.cohesion_impulse;
        const double bt = row.mu * phat, br = rolling_bound(row, phat);
        const double pt = std::clamp(xe[1], -bt, bt);
        const double pr = std::clamp(xe[2] * rj, -br, br);
        apply_impulse<true>(row, vel[row.i], vel[row.j], mass[row.i], mass[row.j], pn - row.pn,
                            pt - row.pt, pr - row.pr);
        row.pn = pn;
        row.pt = pt;
        row.pr = pr;
        xe[0] = pn;
        xe[1] = pt;
        xe[2] = pr / rj;
        x_[3 * r] = xe[0];
        x_[3 * r + 1] = xe[1];
        x_[3 * r + 2] = xe[2];
      }
      mixed = true;
      mixed_input_ = true;
    } else {
      restart();
    }
  }
  f_prev_.swap(f);
  g_prev_.swap(g);
  have_prev_ = true;
  if (!mixed) read_impulses(rows, mass, x_);
  return mixed;
}

}  // namespace compacta
