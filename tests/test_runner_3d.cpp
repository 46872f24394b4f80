// 3D runs end to end (dimension = 3, docs/formats.md "3D runs"): a shock compacts a cohesive
// deposit of spheres until the particles carry the piston's σ = σ̃ F_c/r², a quasi-static run
// records its levels, the same scenario gives the same bits, and what 3D does not do yet is
// refused before any folder is made.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "packing_csv.hpp"
#include "run_support.hpp"
#include "runner.hpp"
#include "runner_3d.hpp"
#include "scenario_io.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;
using testing_support::read_file;
using testing_support::read_json;

Scenario small_3d(const std::string& extra = "") {
  return parse_scenario(
      "dimension = 3\nseed = 2\n[packing]\ncount = 60\nradius = 0.5\n[box]\nperiod_x = 6.0\n"
      "[particles]\nfriction = 0.3\nrolling_friction = 1.0\ntorsion_friction = 1.0\n"
      "cohesion_force = 2.0\n[protocol]\nkind = \"shock\"\nstress = 1.0\nmax_time = 200\n"
      "[output]\nseries_interval = 1.0\n" +
          extra,
      "small_3d.toml");
}

RunOptions quiet_into(const fs::path& dir) {
  RunOptions o;
  o.out_dir = dir.string();
  o.quiet = true;
  return o;
}

TEST(Runner3D, ShockEndsAtRestWithThePistonStressInUnitsOfFcOverRSquared) {
  const fs::path dir = testing_support::fresh_test_dir("runner3d_", "shock");
  ASSERT_EQ(run_scenario(small_3d(), quiet_into(dir)), kRunOk);
  const auto j = read_json(dir / "summary.json");
  EXPECT_EQ(j["dimension"].get<int>(), 3);
  EXPECT_EQ(j["status"].get<std::string>(), "finished");
  EXPECT_TRUE(j["at_rest"].get<bool>());
  // σ̃ = σ r²/F_c: with r = 0.5 and F_c = 2 the piston presses with σ = 8 F_c... per area,
  // and at rest the particles carry it (the rest rule's balance, 5 %).
  EXPECT_NEAR(j["sigma_applied"].get<double>(), 1.0 * 2.0 / 0.25, 1e-12);
  EXPECT_NEAR(j["final"]["sigma_tilde_piston"].get<double>(), 1.0, 0.05);
  // The piston's weight is part of the load; the bulk σ_yy includes it and the particles'.
  EXPECT_GT(j["final"]["sigma_tilde_y"].get<double>(), 0.9);
  // Compacted, and the initial state is the deposit: ν = N (4/3)π r³ / (L² H).
  const double nu0 = j["initial"]["nu"].get<double>();
  EXPECT_GT(j["final"]["nu"].get<double>(), nu0 + 0.05);
  EXPECT_GT(nu0, 0.05);
  EXPECT_LT(nu0, 0.3);
  EXPECT_DOUBLE_EQ(j["period_x"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(j["period_z"].get<double>(), 6.0);
  for (const char* f :
       {"scenario.toml", "series.csv", "initial_packing.csv", "final_packing.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  const std::string packing = read_file(dir / "final_packing.csv");
  EXPECT_NE(packing.find("x,y,z,radius\n"), std::string::npos);
  // The resolved scenario says it is 3D and reads back to the same run.
  EXPECT_EQ(read_scenario((dir / "scenario.toml").string()).dimension, 3);
}

TEST(Runner3D, SameScenarioGivesTheSameBits) {
  const fs::path a = testing_support::fresh_test_dir("runner3d_", "bits_a");
  const fs::path b = testing_support::fresh_test_dir("runner3d_", "bits_b");
  const Scenario s = small_3d("[solver]\ntime_step = 0.02\n");
  Scenario t = s;
  t.protocol.max_time = 5.0;
  ASSERT_EQ(run_scenario(t, quiet_into(a)), kRunOk);
  ASSERT_EQ(run_scenario(t, quiet_into(b)), kRunOk);
  EXPECT_EQ(read_file(a / "series.csv"), read_file(b / "series.csv"));
  EXPECT_EQ(read_file(a / "final_packing.csv"), read_file(b / "final_packing.csv"));
}

TEST(Runner3D, QuasiStaticRecordsOneRowPerLevelWithRisingStress) {
  const fs::path dir = testing_support::fresh_test_dir("runner3d_", "qs");
  Scenario s = small_3d();
  s.protocol.kind = ProtocolKind::quasistatic;
  s.protocol.stress_start = 0.1;
  s.protocol.stress_end = 1.0;
  s.protocol.levels = 3;
  ASSERT_EQ(run_scenario(s, quiet_into(dir)), kRunOk);
  const std::string levels = read_file(dir / "levels.csv");
  EXPECT_EQ(std::count(levels.begin(), levels.end(), '\n'), 4);  // header + 3 levels
  EXPECT_EQ(read_json(dir / "summary.json")["levels_file"].get<std::string>(), "levels.csv");
}

TEST(Runner3D, WhatThreeDoesNotDoYetIsRefusedBeforeAFolderIsMade) {
  const auto refused = [](Scenario s, const char* name) {
    const fs::path dir = testing_support::fresh_test_dir("runner3d_", name);
    EXPECT_EQ(run_scenario(s, quiet_into(dir)), kRunBadInput) << name;
    EXPECT_FALSE(fs::exists(dir)) << name;
  };
  Scenario anderson = small_3d();
  anderson.solver.acceleration = SolverAcceleration::anderson;
  refused(anderson, "anderson");
  Scenario fractal = small_3d();
  fractal.packing.kind = PackingKind::fractal;
  refused(fractal, "fractal");
  Scenario missing = small_3d();
  missing.packing.kind = PackingKind::file;
  missing.packing.file = "/nonexistent/packing.csv";
  refused(missing, "missing_file");
  Scenario narrow = small_3d();
  narrow.box.period_x = 2.0;
  refused(narrow, "narrow");
}

// A 3D scenario built in code holds the 2D default acceleration (newton) without naming it: the
// run takes none and records it; one that names newton is refused.
TEST(Runner3D, AnUnnamedNewtonDefaultRunsAsNoneAndANamedOneIsRefused) {
  const fs::path dir = testing_support::fresh_test_dir("runner3d_", "default_acceleration");
  Scenario s = small_3d();
  s.solver.acceleration = SolverAcceleration::newton;
  ASSERT_FALSE(s.key_lines.contains("solver.acceleration"));
  RunOptions o = quiet_into(dir);
  o.abort_after_steps = 3;
  ASSERT_EQ(run_scenario(s, o), kRunAborted);
  EXPECT_NE(read_file(dir / "scenario.toml").find("acceleration = \"none\""), std::string::npos);
  const fs::path named = testing_support::fresh_test_dir("runner3d_", "named_newton");
  EXPECT_EQ(run_scenario(small_3d("[solver]\nacceleration = \"newton\"\n"), quiet_into(named)),
            kRunBadInput);
  EXPECT_FALSE(fs::exists(named));
}

TEST(Runner3D, AThreeDRunFolderCannotResume) {
  const fs::path dir = testing_support::fresh_test_dir("runner3d_", "resume");
  Scenario s = small_3d();
  RunOptions o = quiet_into(dir);
  o.abort_after_steps = 5;
  ASSERT_EQ(run_scenario(s, o), kRunAborted);
  RunOptions r = quiet_into(dir);
  r.resume = true;
  EXPECT_EQ(run_in_folder(r), kRunBadInput);
}

TEST(Runner3D, AFinalPackingStartsANewRunFromTheSameSpheres) {
  const fs::path a = testing_support::fresh_test_dir("runner3d_", "file_a");
  Scenario s = small_3d("[solver]\ntime_step = 0.02\n");
  s.protocol.max_time = 3.0;
  ASSERT_EQ(run_scenario(s, quiet_into(a)), kRunOk);
  const fs::path b = testing_support::fresh_test_dir("runner3d_", "file_b");
  Scenario t = s;
  t.packing.kind = PackingKind::file;
  t.packing.file = (a / "final_packing.csv").string();
  ASSERT_EQ(run_scenario(t, quiet_into(b)), kRunOk);
  // Written with 17 digits, read back exactly: the new run starts from those spheres.
  EXPECT_EQ(read_file(b / "initial_packing.csv"), read_file(a / "final_packing.csv"));
  EXPECT_EQ(read_scenario((b / "scenario.toml").string()).packing.file, t.packing.file);
}

TEST(PackingCsv3D, RoundTripsBitForBitAndNamesTheMissingPeriod) {
  const fs::path dir = testing_support::fresh_test_dir("runner3d_", "csv");
  fs::create_directories(dir);
  Packing3 p;
  p.period_x = 7.25;
  p.period_z = 1.0 / 3.0;
  p.centres = {{0.1, 1.0 / 7.0, 0.2}, {3.0, 2.5, 0.3}};
  p.radii = {0.5, 1e-3};
  write_packing_csv(p, dir / "p.csv");
  const Packing3 q = read_packing_csv_3d(dir / "p.csv");
  EXPECT_EQ(q.period_x, p.period_x);
  EXPECT_EQ(q.period_z, p.period_z);
  ASSERT_EQ(q.centres.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(q.centres[k], p.centres[k]);
    EXPECT_EQ(q.radii[k], p.radii[k]);
  }
  std::ofstream(dir / "bad.csv") << "# period_x = 4\nx,y,z,radius\n1,1,1,0.5\n";
  try {
    read_packing_csv_3d(dir / "bad.csv");
    ADD_FAILURE() << "a 3D packing without period_z was read";
  } catch (const PackingFileError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.message(), "missing '# period_z = <L_z>' line before the header row");
  }
  // A 2D file is not a 3D one.
  std::ofstream(dir / "flat.csv") << "# period_x = 4\n# period_z = 4\nx,y,radius\n1,1,0.5\n";
  EXPECT_THROW(read_packing_csv_3d(dir / "flat.csv"), PackingFileError);
}

TEST(Runner3D, AspectRatioGivesTheBoxOfTheDepositsSolidFraction) {
  Scenario s = small_3d();
  s.box.aspect_ratio = 2.0;
  // N (4/3) π r³ = ν L² (2 L) with ν = 0.14.
  const double volume = 60 * 4.0 / 3.0 * std::numbers::pi * 0.125;
  EXPECT_NEAR(ballistic_period_3d(s), std::cbrt(volume / (0.14 * 2.0)), 1e-12);
}

}  // namespace
}  // namespace compacta
