#include "solver_newton.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>

#include "contact_law.hpp"

namespace compacta {

struct NormalNewton::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
  Eigen::SparseMatrix<double> matrix;
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs, solution;
};

NormalNewton::NormalNewton() : factor_(std::make_unique<Factor>()) {}
NormalNewton::~NormalNewton() = default;

void NormalNewton::begin() {
  factored_ = false;
}

namespace {

bool active_row(const SolverRow& r, std::uint8_t state) {
  return (state & kClosed) && r.pn + r.cohesion_impulse > 0.0;
}

// ∂/∂P_n of the normal problem's energy at row r: its normal velocity minus the target.
double normal_gradient(const SolverRow& r, std::span<const BodyVelocity> velocity) {
  return dot(velocity[r.j].v - velocity[r.i].v, r.n) - r.target / r.inv_wnn;
}

}  // namespace

bool NormalNewton::factor(std::span<const SolverRow> rows, std::span<const BodyMass> mass,
                          double regularisation) {
  const auto n = static_cast<std::int64_t>(active_.size());
  body_rows_.clear();
  for (std::uint32_t k = 0; k < active_.size(); ++k) {
    const SolverRow& r = rows[active_[k]];
    body_rows_.push_back({r.j, k, 1.0});
    body_rows_.push_back({r.i, k, -1.0});
  }
  // Grouped by body (then by unknown: the same order on every platform), so that each body's
  // rows meet in one run.
  std::sort(body_rows_.begin(), body_rows_.end(), [](const BodyRow& a, const BodyRow& b) {
    return a.body != b.body ? a.body < b.body : a.unknown < b.unknown;
  });
  auto& f = *factor_;
  f.triplets.clear();
  for (std::size_t s = 0; s < body_rows_.size();) {
    std::size_t e = s;
    while (e < body_rows_.size() && body_rows_[e].body == body_rows_[s].body) ++e;
    const Vec2 im = mass[body_rows_[s].body].inv_mass;
    if (im.x != 0.0 || im.y != 0.0) {
      for (std::size_t a = s; a < e; ++a) {
        const Vec2 na = hadamard(im, rows[active_[body_rows_[a].unknown]].n);
        for (std::size_t c = s; c <= a; ++c) {
          const double w = body_rows_[a].sign * body_rows_[c].sign *
                           dot(na, rows[active_[body_rows_[c].unknown]].n);
          // Lower triangle: row ≥ column (unknowns are ascending within a body's run).
          f.triplets.emplace_back(body_rows_[a].unknown, body_rows_[c].unknown, w);
        }
      }
    }
    s = e;
  }
  for (std::uint32_t k = 0; k < active_.size(); ++k) {
    f.triplets.emplace_back(k, k, regularisation / rows[active_[k]].inv_wnn);
  }
  f.matrix.resize(n, n);
  f.matrix.setFromTriplets(f.triplets.begin(), f.triplets.end());
  f.ldlt.compute(f.matrix);
  return f.ldlt.info() == Eigen::Success;
}

void NormalNewton::correct(std::span<SolverRow> rows, std::span<const std::uint8_t> states,
                           std::span<BodyVelocity> velocity, std::span<const BodyMass> mass,
                           double regularisation, NewtonStats& stats) {
  if (!factored_) {
    active_.clear();
    for (std::uint32_t p = 0; p < rows.size(); ++p) {
      if (active_row(rows[p], states[p])) active_.push_back(p);
    }
    if (active_.empty()) return;
    ++stats.factorizations;
    factored_ = true;
    if (!factor(rows, mass, regularisation)) {
      active_.clear();  // not definite: no corrections in this solve
      return;
    }
  }
  const std::size_t n = active_.size();
  if (n == 0) return;
  // Rows that left the active set since the factorization keep their impulse (zero gradient).
  auto& f = *factor_;
  f.rhs.resize(static_cast<std::int64_t>(n));
  gradient_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t p = active_[k];
    gradient_[k] = active_row(rows[p], states[p]) ? normal_gradient(rows[p], velocity) : 0.0;
    f.rhs[static_cast<std::int64_t>(k)] = -gradient_[k];
  }
  f.solution = f.ldlt.solve(f.rhs);
  // Apply the projected step, keeping the old impulses to undo it.
  saved_.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    SolverRow& r = rows[active_[k]];
    const std::uint8_t state = states[active_[k]];
    saved_[3 * k] = r.pn;
    saved_[3 * k + 1] = r.pt;
    saved_[3 * k + 2] = r.pr;
    if (!active_row(r, state)) continue;
    const double pn =
        std::max(r.pn + f.solution[static_cast<std::int64_t>(k)], -r.cohesion_impulse);
    const double phat = pn + r.cohesion_impulse;
    const double bt = r.mu * phat, br = rolling_bound(r, phat);
    const double pt = std::clamp((state & kSliding) ? std::copysign(bt, r.pt) : r.pt, -bt, bt);
    const double pr = std::clamp((state & kRolling) ? std::copysign(br, r.pr) : r.pr, -br, br);
    apply_impulse<true>(r, velocity[r.i], velocity[r.j], mass[r.i], mass[r.j], pn - r.pn, pt - r.pt,
                        pr - r.pr);
    r.pn = pn;
    r.pt = pt;
    r.pr = pr;
  }
  // The energy change along the step, exact for the quadratic normal problem: the mean of the
  // gradients before and after, times the step.
  double change = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const SolverRow& r = rows[active_[k]];
    const double dp = r.pn - saved_[3 * k];
    if (dp != 0.0) change += dp * 0.5 * (gradient_[k] + normal_gradient(r, velocity));
  }
  if (change <= 0.0) {
    ++stats.corrections;
    return;
  }
  for (std::size_t k = n; k-- > 0;) {
    SolverRow& r = rows[active_[k]];
    apply_impulse<true>(r, velocity[r.i], velocity[r.j], mass[r.i], mass[r.j], saved_[3 * k] - r.pn,
                        saved_[3 * k + 1] - r.pt, saved_[3 * k + 2] - r.pr);
    r.pn = saved_[3 * k];
    r.pt = saved_[3 * k + 1];
    r.pr = saved_[3 * k + 2];
  }
}

}  // namespace compacta
