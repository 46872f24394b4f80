// Statics: contact forces of resting bodies equal the weight above them, with no drift.
#include <gtest/gtest.h>

#include <cmath>

#include "world.hpp"

namespace compacta {
namespace {

TEST(Statics, RestingDiskCarriesItsWeightWithoutDrift) {
  for (const double dt : {1e-2, 1e-3}) {
    WorldSettings ws;
    ws.time_step = dt;
    ws.gravity = {0.0, -9.81};
    ws.solver.tolerance = 1e-10;
    World w(ws);
    const BodyId floor = w.add_wall({.point = {0, 0}, .normal = {0, 1}});
    const BodyId d = w.add_disk({.position = {0.0, 1.0}});
    for (int k = 0; k < 200; ++k) w.step();
    const double weight = w.mass(d) * 9.81;
    EXPECT_NEAR(w.contact_force_on(floor).y, -weight, 1e-9 * weight);
    EXPECT_NEAR(w.position(d).y, 1.0, 1e-12);
    EXPECT_NEAR(w.velocity(d).y, 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace compacta
