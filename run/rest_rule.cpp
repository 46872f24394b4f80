#include "rest_rule.hpp"

#include <algorithm>
#include <cmath>

namespace compacta {

RestBounds rest_bounds(const Scenario& s, double load) {
  const ProtocolSpec& p = s.protocol;
  RestBounds b;
  b.steps = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(p.rest_time / s.time_step)));
  b.time_step = s.time_step;
  b.velocity = p.rest_velocity;
  b.kinetic = p.rest_energy * s.particles.cohesion_force * s.packing.radius;
  b.load = load;
  // Relative to the larger of the load and the cohesive stress F_c/r: the solver's tolerance is
  // relative to the total impulse, which below σ̃ ~ 1 the necks' forces dominate (measured at
  // ε = 1e-4: piston-stress jitter ±0.008 F_c/r at σ̃ = 0.03, ±0.03 at σ̃ = 1).
  b.stress_floor = sigma_of(s, 1.0);  // F_c/r^(d−1)
  b.stress_tolerance = p.rest_stress_tolerance;
  b.check_balance = p.kind != ProtocolKind::strain;
  b.require_converged = p.rest_converged;
  return b;
}

bool rest_after_step(RestRule rule, const RestBounds& b, const RestSample& x, RestState& st) {
  const auto balanced = [&](double stress) {
    return !b.check_balance ||
           std::abs(stress - b.load) <= b.stress_tolerance * std::max(b.load, b.stress_floor);
  };
  if (rule == RestRule::strict) {
    const bool quiet = std::abs(x.piston_vy) < b.velocity &&
                       (x.converged || !b.require_converged) && x.kinetic < b.kinetic &&
                       balanced(x.piston_stress);
    st.quiet_steps = quiet ? st.quiet_steps + 1 : 0;
    return st.quiet_steps >= b.steps;
  }
  // Settled: means over a window of rest_time. A solver that stops at its tolerance leaves the
  // velocities and forces of a jammed packing jittering around their rest values; the means
  // see through the jitter where per-step bounds never hold. Windows follow each other, so a
  // run comes to rest at most two windows after it has settled. No kinetic-energy bound: the
  // jitter's kinetic energy scales with ε² (measured at N = 242, ε = 10⁻³: 10⁻⁸ F_c r per
  // particle, the strict bound, while the piston crept by 3·10⁻⁶ r per unit time).
  if (st.window_steps == 0) {
    st.window_y0 = x.piston_y;
    st.window_kinetic = 0.0;
    st.window_stress = 0.0;
  }
  ++st.window_steps;
  st.window_kinetic += x.kinetic;
  st.window_stress += x.piston_stress;
  if (st.window_steps < b.steps) return false;
  const double w = static_cast<double>(st.window_steps);
  const double speed = std::abs(x.piston_y - st.window_y0) / (w * b.time_step);
  st.window_steps = 0;
  st.last_speed = speed;
  st.last_kinetic = st.window_kinetic / w;
  st.last_stress = st.window_stress / w;
  ++st.windows;
  return speed < b.velocity && balanced(st.window_stress / w);
}

}  // namespace compacta
