// The checks of what a World (2D) or World3 is given, shared by both: a setting out of its range
// is refused with std::invalid_argument naming it.
#pragma once

#include <stdexcept>

#include "settings.hpp"

namespace compacta {

inline void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(what);
}

inline void validate(const Material& m) {
  require(m.friction >= 0 && m.rolling_friction >= 0 && m.torsion_friction >= 0,
          "friction coefficients must be >= 0");
  require(m.cohesion_force >= 0, "cohesion force F_c must be >= 0");
  require(m.cohesion_range > 0, "cohesion range d_c must be > 0");
  require(m.rolling_law == RollingLaw::load || m.rolling_law == RollingLaw::neck,
          "unknown rolling law");
}

inline void validate(const WorldSettings& settings) {
  require(settings.time_step > 0, "time step must be > 0");
  require(!settings.periodic_x || settings.period_x > 0, "periodic L_x must be > 0");
  require(settings.alert_distance >= 0, "alert distance must be >= 0");
  require(settings.solver.tolerance > 0, "solver tolerance must be > 0");
  require(settings.solver.max_sweeps >= 1, "max_sweeps must be >= 1");
  validate(settings.particle_material);
}

}  // namespace compacta
