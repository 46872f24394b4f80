// The energy books of a run close (docs/formats.md, "Energy books"): the work of the piston's
// drive and of gravity equals the kinetic energies gained (particles and piston) plus what the
// contacts dissipated plus the piston's impact losses, ½ M_p Σ (Δv_p)², to 10⁻⁶ of the work, in
// a shock compaction, at two time steps.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "runner.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k) {
      if (header[k] == name) return rows[row][k];
    }
    ADD_FAILURE() << "no column " << name;
    return std::nan("");
  }
};

Table read_csv(const fs::path& p) {
  Table t;
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) t.header.push_back(h);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) row.push_back(std::strtod(c.c_str(), nullptr));
    t.rows.push_back(row);
  }
  return t;
}

// A shock: 30 cohesive disks hit by a piston of their own mass at σ̃ = 1, with gravity.
Scenario shock(double dt) {
  Scenario s;
  s.packing.count = 30;
  s.box.period_x = 10.0;
  s.protocol.stress = 1.0;
  s.protocol.max_time = 40.0;
  s.protocol.rest_time = 0.3;
  s.gravity = 0.05;
  s.time_step = dt;
  s.solver.tolerance = 1e-6;
  s.solver.max_sweeps = 300;
  s.output.series_interval = 0.1;
  s.output.profile_interval = 0.0;
  s.output.png = false;
  return s;
}

void expect_books_close(double dt) {
  const fs::path dir = fs::path(testing::TempDir()) / ("books_" + std::to_string(dt));
  fs::remove_all(dir);
  RunOptions o;
  o.out_dir = dir.string();
  o.quiet = true;
  const Scenario s = shock(dt);
  ASSERT_EQ(run_scenario(s, o), kRunOk);
  const Table t = read_csv(dir / "series.csv");
  ASSERT_GT(t.rows.size(), 10u);
  const double force = s.protocol.stress * s.box.period_x;  // σ = σ̃ F_c/r, r = F_c = 1
  const double y0 = t.at(0, "piston_y");
  double worst = 0.0;
  double shock_loss = 0.0;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const double drop = y0 - t.at(k, "piston_y");
    // The drive's work is F times the piston's travel, to rounding.
    EXPECT_NEAR(t.at(k, "drive_work"), force * drop, 1e-9 * (1.0 + force * std::abs(drop)));
    const double work =
        t.at(k, "drive_work") + t.at(k, "piston_gravity_work") + t.at(k, "gravity_work");
    const double books = (t.at(k, "kinetic_energy") - t.at(0, "kinetic_energy")) +
                         (t.at(k, "piston_kinetic_energy") - t.at(0, "piston_kinetic_energy")) +
                         t.at(k, "dissipated_energy") + t.at(k, "piston_impact_loss");
    worst = std::max(worst, std::abs(work - books) / std::max(1e-300, std::abs(work)));
    shock_loss = t.at(k, "piston_impact_loss") / std::max(1e-300, work);
  }
  EXPECT_LT(worst, 1e-6) << "dt = " << dt;
  // The losses are there to be booked: of the order of 10⁻³…10⁻² of the work at these Δt.
  EXPECT_GT(shock_loss, 1e-4) << "dt = " << dt;
  EXPECT_GE(t.at(t.rows.size() - 1, "dissipated_energy"), 0.0);
}

TEST(EnergyBooks, WorkEqualsKineticEnergiesPlusDissipationAtDt1em2) {
  expect_books_close(1e-2);
}

TEST(EnergyBooks, WorkEqualsKineticEnergiesPlusDissipationAtDt5em3) {
  expect_books_close(5e-3);
}

}  // namespace
}  // namespace compacta
