// Coordinates in a periodic box, shared by the 2D and 3D packings (packings.cpp,
// packings_3d.cpp).
#pragma once

#include <cmath>

namespace compacta {

// A difference reduced to the minimum image, in [−L/2, L/2] (exact: IEEE remainder).
inline double min_image(double d, double period) {
  return std::remainder(d, period);
}

// x wrapped into [0, L) for |x| < 2L.
inline double wrap(double x, double period) {
  if (x < 0.0) x += period;
  if (x >= period) x -= period;
  return x < period ? x : 0.0;
}

}  // namespace compacta
