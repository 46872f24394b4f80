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
  bool built = false, definite = false;
  // Scratch kept between steps (no allocation once warm): the triplets, the rhs and the step.
  std::vector<Eigen::Triplet<double>> triplets;
  Eigen::VectorXd rhs, step;
};

NormalNewton::NormalNewton()
    : factor_(std::make_unique<Factor>()), damped_(std::make_unique<Factor>()) {}
NormalNewton::~NormalNewton() = default;

void NormalNewton::begin() {
  factored_ = false;
  prefer_damped_ = false;
  failures_ = 0;
}

namespace {

bool active_row(const SolverRow& r, std::uint8_t state) {
  return (state & kClosed) && r.pn + r.cohesion_impulse > 0.0;
}

// ∂E/∂(P_n, P_t, P_r) at row r of the energy E = ½PᵀWP + qᵀP of the contact problem (the
// kinetic energy of the end-of-step velocities, less the work against the gap targets): the
// row's normal velocity minus its target, its sliding velocity and its rolling velocity.
struct RowGradient {
  double n, t, r;
};
RowGradient gradient(const SolverRow& r, std::span<const BodyVelocity> velocity,
                     std::span<const BodyMass> mass) {
  const BodyVelocity& bi = velocity[r.i];
  const BodyVelocity& bj = velocity[r.j];
  const Vec2 dv = bj.v - bi.v;
  return {dot(dv, r.n) - r.target / r.inv_wnn,
          dot(dv, perp(r.n)) - mass[r.j].radius * bj.w - mass[r.i].radius * bi.w, bj.w - bi.w};
}

}  // namespace

void NormalNewton::assemble(std::span<const SolverRow> rows, std::span<const BodyMass> mass) {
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
  triplets_.clear();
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
          triplets_.push_back({body_rows_[a].unknown, body_rows_[c].unknown, w});
        }
      }
    }
    s = e;
  }
}

bool NormalNewton::factor(Factor& f, std::span<const SolverRow> rows, double regularisation) {
  const auto n = static_cast<std::int64_t>(active_.size());
  f.triplets.clear();
  for (const Entry& e : triplets_) f.triplets.emplace_back(e.row, e.column, e.value);
  for (std::uint32_t k = 0; k < active_.size(); ++k) {
    f.triplets.emplace_back(k, k, regularisation / rows[active_[k]].inv_wnn);
  }
  f.matrix.resize(n, n);
  f.matrix.setFromTriplets(f.triplets.begin(), f.triplets.end());
  f.ldlt.compute(f.matrix);
  f.built = true;
  f.definite = f.ldlt.info() == Eigen::Success;
  return f.definite;
}

bool NormalNewton::try_step(Factor& f, std::span<SolverRow> rows,
                            std::span<const std::uint8_t> states, std::span<BodyVelocity> velocity,
                            std::span<const BodyMass> mass, bool whole_energy) {
  const std::size_t n = active_.size();
  f.rhs.resize(static_cast<std::int64_t>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t p = active_[k];
    // Rows that left the active set since the factorization keep their impulse (zero rhs).
    f.rhs[static_cast<std::int64_t>(k)] = active_row(rows[p], states[p]) ? -gradient_[3 * k] : 0.0;
  }
  f.step = f.ldlt.solve(f.rhs);
  const Eigen::VectorXd& step = f.step;
  // Apply the projected step, keeping the old impulses to undo it.
  for (std::size_t k = 0; k < n; ++k) {
    SolverRow& r = rows[active_[k]];
    const std::uint8_t state = states[active_[k]];
    saved_[3 * k] = r.pn;
    saved_[3 * k + 1] = r.pt;
    saved_[3 * k + 2] = r.pr;
    if (!active_row(r, state)) continue;
    const double pn = std::max(r.pn + step[static_cast<std::int64_t>(k)], -r.cohesion_impulse);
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
  // The change of E along the step, exact for the quadratic E: the mean of the gradients before
  // and after, times the step, over all three impulses (the projection moves the tangential and
  // rolling impulses of the sliding, rolling and clamped rows too).
  double change = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const SolverRow& r = rows[active_[k]];
    const RowGradient g = gradient(r, velocity, mass);
    change += (r.pn - saved_[3 * k]) * 0.5 * (gradient_[3 * k] + g.n);
    if (whole_energy) {
      change += (r.pt - saved_[3 * k + 1]) * 0.5 * (gradient_[3 * k + 1] + g.t) +
                (r.pr - saved_[3 * k + 2]) * 0.5 * (gradient_[3 * k + 2] + g.r);
    }
  }
  if (change <= 0.0) return true;
  for (std::size_t k = n; k-- > 0;) {
    SolverRow& r = rows[active_[k]];
    apply_impulse<true>(r, velocity[r.i], velocity[r.j], mass[r.i], mass[r.j], saved_[3 * k] - r.pn,
                        saved_[3 * k + 1] - r.pt, saved_[3 * k + 2] - r.pr);
    r.pn = saved_[3 * k];
    r.pt = saved_[3 * k + 1];
    r.pr = saved_[3 * k + 2];
  }
  return false;
}

void NormalNewton::correct(std::span<SolverRow> rows, std::span<const std::uint8_t> states,
                           std::span<BodyVelocity> velocity, std::span<const BodyMass> mass,
                           double regularisation, double damped_regularisation,
                           NewtonStats& stats) {
  if (!factored_) {
    factored_ = true;
    active_.clear();
    for (std::uint32_t p = 0; p < rows.size(); ++p) {
      if (active_row(rows[p], states[p])) active_.push_back(p);
    }
    damped_->built = false;
    if (active_.empty()) return;
    assemble(rows, mass);
    ++stats.factorizations;
    if (!factor(*factor_, rows, regularisation)) {
      active_.clear();  // not definite: no corrections in this solve
      return;
    }
  }
  const std::size_t n = active_.size();
  // A solve whose corrections keep being undone stops trying (each costs two solves and two
  // passes over the rows); one whose damped steps are kept goes on with them alone.
  if (n == 0 || failures_ >= kMaxFailedCorrections) return;
  gradient_.resize(3 * n);
  saved_.resize(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    const RowGradient g = gradient(rows[active_[k]], velocity, mass);
    gradient_[3 * k] = g.n;
    gradient_[3 * k + 1] = g.t;
    gradient_[3 * k + 2] = g.r;
  }
  if (!prefer_damped_ && try_step(*factor_, rows, states, velocity, mass, false)) {
    ++stats.corrections;
    failures_ = 0;
    return;
  }
  // Undone: the system is too near singular for this gradient (near self-stress states of a
  // jammed packing take most of the step and the projection spoils it). The damped system
  // (larger δ), factored at the first need in this solve, gives a shorter, safer step, kept only
  // if it lowers the whole energy (the projection moves P_t and P_r of many rows).
  if (damped_regularisation > regularisation) {
    if (!damped_->built) {
      ++stats.factorizations;
      factor(*damped_, rows, damped_regularisation);
    }
    if (damped_->definite && try_step(*damped_, rows, states, velocity, mass, true)) {
      ++stats.corrections;
      prefer_damped_ = true;
      failures_ = 0;
      return;
    }
  }
  ++failures_;
}

}  // namespace compacta
