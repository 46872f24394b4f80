#include "output_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace compacta {

namespace {

// An interval of time as a whole number of steps, at least one; none for interval <= 0.
std::uint64_t steps_for(double interval, double dt) {
  if (interval <= 0.0) return 0;
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval / dt)));
}

}  // namespace

OutputSchedule::OutputSchedule(const Scenario& s)
    : series(steps_for(s.output.series_interval, s.time_step)),
      profile(steps_for(s.output.profile_interval, s.time_step)),
      vtk(steps_for(s.output.vtk_interval, s.time_step)),
      png(steps_for(s.output.png_interval, s.time_step)),
      checkpoint(static_cast<std::uint64_t>(s.output.checkpoint_steps)) {}

}  // namespace compacta
