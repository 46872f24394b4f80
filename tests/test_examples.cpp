// The example scenarios a new user copies are valid, and every packing kind builds a runnable
// compaction box.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "packing_csv.hpp"
#include "packing_setup.hpp"
#include "packings.hpp"
#include "runner.hpp"
#include "scenario_io.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

TEST(Examples, EveryExampleScenarioIsValid) {
  int count = 0;
  for (const auto& e : fs::directory_iterator(fs::path(COMPACTA_SOURCE_DIR) / "examples")) {
    if (e.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(read_scenario(e.path().string())) << e.path();
    ++count;
  }
  EXPECT_GE(count, 5);
}

TEST(Examples, PackingFromACsvFileIsTheOneInTheFile) {
  const fs::path dir = fs::path(testing::TempDir()) / "csv_packing";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const Packing p = ballistic_deposit({.count = 25, .period_x = 10.0, .seed = 3});
  write_packing_csv(p, dir / "deposit.csv");
  std::ofstream(dir / "s.toml") << "[packing]\nkind = \"file\"\nfile = \"deposit.csv\"\n"
                                   "[protocol]\nmax_time = 5.0\n[output]\npng = false\n";
  const Scenario s = read_scenario((dir / "s.toml").string());
  const Packing back = make_initial_packing(s);
  ASSERT_EQ(back.centres.size(), p.centres.size());
  for (std::size_t k = 0; k < p.centres.size(); ++k) EXPECT_EQ(back.centres[k], p.centres[k]);
  EXPECT_EQ(back.period_x, 10.0);
  RunOptions o;
  o.out_dir = (dir / "run").string();
  o.quiet = true;
  ASSERT_EQ(run_scenario(s, o), kRunOk);
  std::ifstream in(dir / "run" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  const double area = 25 * 3.14159265358979323846;
  double top = 0;
  for (const Vec2 c : p.centres) top = std::max(top, c.y + 1.0);
  EXPECT_NEAR(j["initial"]["nu"].get<double>(), area / (10.0 * top), 1e-12);
}

TEST(Examples, FractalPackingRunsUnderThePiston) {
  Scenario s;
  s.packing.kind = PackingKind::fractal;
  s.packing.fractal_levels = 1;
  s.packing.fractal_generator = 4;
  s.packing.fractal_tiles_x = 3;
  const Packing p = make_initial_packing(s);
  World w(WorldSettings{.time_step = 5e-3,
                        .periodic_x = true,
                        .period_x = p.period_x,
                        .particle_material = s.particles});
  const auto box = place_packing(w, s, p);
  // Interior disks of the lattice touch four neighbours: necks on every touching pair.
  const auto stats = packing_stats(p, 1e-9);
  EXPECT_EQ(w.run_stats().necks_formed,
            static_cast<std::uint64_t>(stats.disk_contacts));  // the floor is not cohesive
  EXPECT_EQ(box.disks.size(), p.centres.size());
}

}  // namespace
}  // namespace compacta
