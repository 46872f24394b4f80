// The per-step constraint row of a 3D contact (issue 14): the counterpart of ContactRow
// (contact_set.hpp) with the impulses of a sphere contact, in the frame of the unit normal n from
// i to j (contact_law_3d.hpp): P_n, P_t (tangent plane), P_r (rolling, tangent plane), P_o
// (torsion, about n).
#pragma once

#include <cstdint>

#include "contact_law.hpp"
#include "contact_law_3d.hpp"
#include "vec3.hpp"

namespace compacta {

struct ContactRow3 {
  std::uint32_t i = 0, j = 0;   // bodies; the impulse acts on j, its opposite on i
  Vec3 n{};                     // unit normal from i to j
  double ri = 0.0, rj = 0.0;    // radii turning tangential impulses into torques (0 for planes)
  Delassus3 w{};                // Delassus block (contact_law_3d.hpp)
  double un_target = 0.0;       // −h/Δt: the normal velocity that closes the gap exactly
  double cohesion_impulse = 0;  // F_c Δt if the pair has a neck, else 0
  double mu = 0.0;              // μ
  // μ_r r̄ and μ_o r̄ [length], negative under RollingLaw::neck (solver_bounds.hpp)
  double roll_arm = 0.0, torsion_arm = 0.0;
  double pn = 0.0;  // impulses Δt (R_n, R_t, T_r, T_o)
  Vec3 pt{}, pr{};
  double po = 0.0;
  std::uint8_t state = kOpen;
};

}  // namespace compacta
