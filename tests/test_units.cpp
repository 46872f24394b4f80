// Rigid particles have no length, mass or time scale of their own besides r, ρ r² and F_c
// (docs/physics.md §1): a scenario with every length ×4, every mass ×8 and every time ×2 (all
// values in their units) compacts to the same solid fraction. The engine's alert distance is
// given in radii (solver.alert_distance) for this.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "runner.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

Scenario shock() {
  Scenario s;
  s.packing.count = 30;
  s.packing.capture_distance = 0.2;
  s.box.period_x = 10.0;
  s.protocol.stress = 1.0;
  s.protocol.max_time = 40.0;
  s.protocol.rest_time = 0.3;
  s.gravity = 0.05;
  s.time_step = 1e-2;
  s.solver.tolerance = 1e-6;
  s.solver.max_sweeps = 300;
  s.output.series_interval = 0.1;
  s.output.profile_interval = 1.0;
  s.output.profile_bins = 4;
  s.output.png = false;
  return s;
}

// The same scenario in units L = length, M = mass, T = time (powers of two: every product
// of the run scales exactly).
Scenario scaled(Scenario s, double L, double M, double T) {
  const double force = M * L / (T * T);
  s.packing.radius *= L;
  s.packing.density *= M / (L * L);
  s.packing.capture_distance *= L;
  s.box.period_x *= L;
  s.particles.cohesion_force *= force;
  s.particles.cohesion_range *= L;
  s.floor.cohesion_range *= L;
  s.piston_material.cohesion_range *= L;
  s.gravity *= L / (T * T);
  s.time_step *= T;
  s.protocol.max_time *= T;
  s.protocol.rest_time *= T;
  s.protocol.rest_velocity *= L / T;
  s.protocol.velocity *= L / T;
  s.output.series_interval *= T;
  s.output.profile_interval *= T;
  return s;
}

nlohmann::json run(const Scenario& s, const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("units_" + name);
  fs::remove_all(dir);
  RunOptions o;
  o.out_dir = dir.string();
  o.quiet = true;
  EXPECT_EQ(run_scenario(s, o), kRunOk);
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in);
}

TEST(Units, ScalingLengthsMassesAndTimesLeavesTheSolidFractionUnchanged) {
  const auto a = run(shock(), "unit");
  const auto b = run(scaled(shock(), 4.0, 8.0, 2.0), "scaled");
  const double nu_a = a["final"]["nu"].get<double>();
  const double nu_b = b["final"]["nu"].get<double>();
  EXPECT_NEAR(nu_b, nu_a, 1e-12 * nu_a);
  EXPECT_EQ(nu_b, nu_a);  // in fact bit for bit
  EXPECT_EQ(a["steps"], b["steps"]);
  EXPECT_EQ(a["initial"]["nu"], b["initial"]["nu"]);
  // σ̃ is dimensionless: the same in both unit systems.
  EXPECT_NEAR(b["final"]["sigma_tilde_y"].get<double>(), a["final"]["sigma_tilde_y"].get<double>(),
              1e-9);
}

TEST(Units, TheAlertDistanceIsInRadii) {
  // What main did (an absolute 0.1 whatever r): the scaled scenario with a = 0.1/4 r. It takes
  // other rows, hence another solver path, and is not the same run.
  Scenario absolute = scaled(shock(), 4.0, 8.0, 2.0);
  absolute.solver_alert_distance = 0.025;
  const auto a = run(shock(), "unit_alert");
  const auto c = run(absolute, "absolute_alert");
  EXPECT_NE(a["final"]["nu"].get<double>(), c["final"]["nu"].get<double>());
}

}  // namespace
}  // namespace compacta
