#include "progress.hpp"

#include <algorithm>
#include <cstdio>

#include "measure.hpp"

namespace compacta {

void ProgressLog::log(const World& world, const scenes::CompactionBox& box, const Scenario& s,
                      const RunState& state, double nu_max,
                      std::chrono::steady_clock::time_point since, bool force) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (!force && since_last < (bar_ ? 0.2 : 5.0)) return;
  last_ = now;
  const Measurement m = measure(world, box, nu_max);
  const double elapsed = std::chrono::duration<double>(now - since).count();
  const double level_time = static_cast<double>(state.step - state.level_start_step) * s.time_step;
  const double frac = std::min(1.0, level_time / s.protocol.max_time);
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0.0;
  char line[256];
  std::snprintf(line, sizeof line,
                "step %9llu  t %9.3f  nu %.4f  piston v %+.2e  sweeps %4d  eta <= %.0f s",
                static_cast<unsigned long long>(state.step), world.time(), m.nu, m.piston_vy,
                world.last_step().sweeps, eta);
  if (bar_) {
    const int width = 20;
    const int filled = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r[%.*s%*s] %s", filled, "####################", width - filled, "",
                 line);
    if (force) std::fprintf(stderr, "\n");
  } else {
    std::printf("%s\n", line);
    std::fflush(stdout);
  }
}

}  // namespace compacta
