// Every blow-up ends as "diverged" (docs/formats.md, "When a run ends"): exit status 3,
// summary.json written with that status, the last good checkpoint kept for --resume.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "divergence.hpp"
#include "run_support.hpp"
#include "runner.hpp"
#include "scenario_io.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  return testing_support::fresh_test_dir("diverge_", name);
}

std::string status_of(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  return nlohmann::json::parse(in)["status"].get<std::string>();
}

Scenario small_scenario() {
  Scenario s;
  s.packing.count = 20;
  s.box.period_x = 10.0;
  s.protocol.max_time = 30.0;
  s.protocol.rest_time = 0.3;
  s.time_step = 1e-2;
  s.solver.tolerance = 1e-6;
  s.solver.max_sweeps = 300;
  s.output.checkpoint_steps = 50;
  s.output.png = false;
  return s;
}

RunOptions options(const fs::path& dir) {
  RunOptions o;
  o.out_dir = dir.string();
  o.quiet = true;
  return o;
}

TEST(Divergence, AParticleFasterThanTheBoxIsWideDivergesWithASummaryNotAnError) {
  // 10⁹ r per time unit: the engine cannot place the pairs of the next step (the periodic box
  // is narrower than the body's reach). Before: exit 1, "periodic box too narrow", no summary.
  const fs::path dir = fresh_dir("fast");
  RunOptions o = options(dir);
  o.fault_at_step = 120;
  o.fault_velocity = 1e9;
  ASSERT_EQ(run_scenario(small_scenario(), o), kRunDiverged);
  EXPECT_EQ(status_of(dir), "diverged");
  RunOptions r = options(dir);
  r.resume = true;
  EXPECT_EQ(run_in_folder(r), kRunOk);  // from the last good checkpoint (step 100)
  EXPECT_EQ(status_of(dir), "finished");
}

TEST(Divergence, ALargeTimeStepThatBlowsUpTheVminRunExitsThree) {
  // examples/vmin.toml with Δt = 5 (within the sanity range of solver.time_step).
  const fs::path dir = fresh_dir("vmin_dt5");
  const fs::path scenario = fresh_dir("vmin_dt5.toml");
  Scenario s = read_scenario(std::string(COMPACTA_SOURCE_DIR) + "/examples/vmin.toml");
  s.time_step = 5.0;
  s.output.png = false;
  std::ofstream(scenario) << write_scenario(s);
  const int rc = std::system((std::string(COMPACTA_EXE) + " run " + scenario.string() + " --out " +
                              dir.string() + " >/dev/null 2>&1")
                                 .c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 3);
  EXPECT_EQ(status_of(dir), "diverged");
  EXPECT_TRUE(fs::exists(dir / "checkpoint.bin"));
}

// A compaction box of `n` unit disks stacked at x = 1 (overlapping when `spacing` < 2) under a
// piston at `top`.
struct Box {
  World world;
  scenes::CompactionBox box;
};

Box stack(int n, double spacing, double top) {
  WorldSettings ws;
  ws.periodic_x = true;
  ws.period_x = 8.0;
  Box b{World(ws), {}};
  for (int k = 0; k < n; ++k) {
    b.box.disks.push_back(b.world.add_disk({.position = {1.0, 1.0 + spacing * k}, .radius = 1.0}));
  }
  b.box.floor = b.world.add_wall({.point = {0.0, 0.0}, .normal = {0.0, 1.0}});
  b.box.piston = b.world.add_piston({.y = top});
  return b;
}

TEST(Divergence, ASolidFractionAboveOneIsABlowUp) {
  // Ten disks squeezed into a box that holds the area of two (ν = 10π/16 ≈ 1.96).
  const Box b = stack(10, 0.1, 2.0);
  Scenario s;
  RunState st;
  const std::string why = divergence(b.world, b.box, s, st);
  EXPECT_NE(why.find("solid fraction"), std::string::npos) << why;
  const Box fine = stack(3, 2.0, 6.0);
  EXPECT_EQ(divergence(fine.world, fine.box, s, st), "");
}

TEST(Divergence, KineticEnergyGainedWithoutWorkIsABlowUp) {
  Box b = stack(3, 2.0, 6.0);
  Scenario s;
  RunState st;  // no work done, nothing moving at the start
  b.world.set_velocity(b.box.disks[1], {3.0, 0.0}, 0.0);
  const std::string why = divergence(b.world, b.box, s, st);
  EXPECT_NE(why.find("kinetic energy"), std::string::npos) << why;
  st.piston_work = 100.0;  // the same energy, supplied by the piston: no blow-up
  EXPECT_EQ(divergence(b.world, b.box, s, st), "");
}

TEST(Divergence, APistonBelowTheFloorIsABlowUp) {
  const Box b = stack(0, 2.0, -1.0);
  Scenario s;
  EXPECT_NE(divergence(b.world, b.box, s, RunState{}), "");
}

}  // namespace
}  // namespace compacta
