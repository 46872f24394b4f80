// Scenario files: every key maps onto the settings structs; bad input is rejected with the file,
// the line and the key, and the resolved scenario reads back to the same settings.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "constants.hpp"
#include "scenario_io.hpp"
#include "scenario_keys.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

ScenarioIssue first_issue(const std::string& text) {
  try {
    parse_scenario(text, "bad.toml");
  } catch (const ScenarioError& e) {
    return e.issues().front();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return {};
}

TEST(Scenario, KeysMapOntoTheSettings) {
  const Scenario s = parse_scenario(R"(
seed = 7
[packing]
kind = "ballistic"
count = 123
capture_distance = 0.25
[particles]
friction = 0.4
rolling_friction = 0.05
rolling_law = "neck"
cohesion_force = 2.0
cohesion_range = 0.002
[floor]
friction = 0.1
[protocol]
kind = "quasistatic"
stress_start = 0.1
stress_end = 5
levels = 4
[solver]
time_step = 0.001
tolerance = 1e-6
order = "fixed"
)",
                                    "ok.toml");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.packing.count, 123);
  EXPECT_EQ(s.packing.capture_distance, 0.25);
  EXPECT_EQ(s.particles.friction, 0.4);
  EXPECT_EQ(s.particles.rolling_friction, 0.05);
  EXPECT_EQ(s.particles.rolling_law, RollingLaw::neck);
  EXPECT_EQ(s.floor.rolling_law, RollingLaw::load);  // the default
  EXPECT_EQ(s.particles.cohesion_force, 2.0);
  EXPECT_EQ(s.particles.cohesion_range, 0.002);
  EXPECT_EQ(s.floor.friction, 0.1);
  EXPECT_EQ(s.protocol.kind, ProtocolKind::quasistatic);
  EXPECT_EQ(s.protocol.stress_end, 5.0);  // an integer is accepted for a float key
  EXPECT_EQ(s.protocol.levels, 4);
  EXPECT_EQ(s.time_step, 0.001);
  EXPECT_EQ(s.solver.order, SweepOrder::fixed);
}

TEST(Scenario, SpheresDefaultToAQuarterOfTheDiskTimeStep) {
  // The 3D convergence measurement (run/constants.hpp): an unset Δt follows the dimension, a set
  // one is kept, and the resolved scenario of a 3D run reads back with its Δt.
  const Scenario disks = parse_scenario("seed = 1\n", "2d.toml");
  const Scenario spheres = parse_scenario("dimension = 3\n", "3d.toml");
  EXPECT_EQ(disks.time_step, 1e-2);
  EXPECT_EQ(spheres.time_step, kTimeStep3D);
  EXPECT_EQ(kTimeStep3D, disks.time_step / 4);
  EXPECT_EQ(parse_scenario("dimension = 3\n[solver]\ntime_step = 0.01\n", "a.toml").time_step,
            0.01);
  EXPECT_EQ(parse_scenario(write_scenario(spheres), "r.toml").time_step, kTimeStep3D);
}

TEST(Scenario, TheNewtonDefaultIsForDisksAndSpheresGetNoneUnlessTheyNameOne) {
  // The Newton correction (docs/physics.md M11d) is 2D only: it is the scenario default for disks,
  // an unset acceleration of a 3D scenario is none, a named one is kept (and refused by the run).
  EXPECT_EQ(parse_scenario("seed = 1\n", "2d.toml").solver.acceleration,
            SolverAcceleration::newton);
  EXPECT_EQ(parse_scenario("dimension = 3\n", "3d.toml").solver.acceleration,
            SolverAcceleration::none);
  EXPECT_EQ(parse_scenario("dimension = 3\n[solver]\nacceleration = \"newton\"\n", "a.toml")
                .solver.acceleration,
            SolverAcceleration::newton);
  EXPECT_EQ(Scenario{}.solver.acceleration, SolverAcceleration::newton);
  EXPECT_EQ(SolverSettings{}.acceleration, SolverAcceleration::none);  // a bare World's default
}

TEST(Scenario, ResolvedScenarioReadsBackToTheSameSettings) {
  Scenario s;
  s.seed = 42;
  s.time_step = 1.0 / 3.0;  // needs all 17 digits
  s.particles.friction = 0.123456789012345678;
  s.protocol.kind = ProtocolKind::strain;
  s.packing.file = "a \"quoted\" name.csv";
  const std::string text = write_scenario(s);
  const Scenario back = parse_scenario(text, "resolved.toml");
  EXPECT_EQ(write_scenario(back), text);
  EXPECT_EQ(back.time_step, s.time_step);
  EXPECT_EQ(back.particles.friction, s.particles.friction);
  EXPECT_EQ(back.packing.file, s.packing.file);
}

TEST(Scenario, UnknownKeyIsNamedWithItsLine) {
  const auto i = first_issue("seed = 1\n[particles]\nfriction = 0.3\nfricton = 0.2\n");
  EXPECT_EQ(i.file, "bad.toml");
  EXPECT_EQ(i.line, 4);
  EXPECT_EQ(i.key, "particles.fricton");
  EXPECT_NE(i.message.find("unknown key"), std::string::npos);
}

TEST(Scenario, WrongTypeIsNamedWithItsLine) {
  const auto i = first_issue("[packing]\n\ncount = \"many\"\n");
  EXPECT_EQ(i.line, 3);
  EXPECT_EQ(i.key, "packing.count");
  EXPECT_NE(i.message.find("integer"), std::string::npos);
  const auto j = first_issue("[packing]\ncount = 1.5\n");
  EXPECT_EQ(j.key, "packing.count");
  const auto k = first_issue("[output]\npng = 1\n");
  EXPECT_EQ(k.key, "output.png");
}

TEST(Scenario, ValueOutOfRangeIsNamedWithItsLine) {
  const auto i = first_issue("[particles]\nfriction = -0.1\n");
  EXPECT_EQ(i.line, 2);
  EXPECT_EQ(i.key, "particles.friction");
  EXPECT_NE(i.message.find("out of range"), std::string::npos);
  EXPECT_EQ(first_issue("[solver]\ntime_step = 0\n").key, "solver.time_step");
  EXPECT_EQ(first_issue("[protocol]\nkind = \"explode\"\n").key, "protocol.kind");
  EXPECT_EQ(first_issue("[packing]\ncount = 0\n").key, "packing.count");
}

TEST(Scenario, SyntaxErrorGivesTheLine) {
  const auto i = first_issue("seed = 1\n[packing\ncount = 3\n");
  EXPECT_EQ(i.line, 2);
}

TEST(Scenario, ImpossibleSetupsAreRejected) {
  EXPECT_EQ(first_issue("[box]\nperiod_x = 3.0\n").key, "box.period_x");
  EXPECT_EQ(first_issue("[packing]\nkind = \"file\"\n").key, "packing.file");
  EXPECT_EQ(first_issue("[packing]\nkind = \"file\"\nfile = \"nope.csv\"\n").key, "packing.file");
  EXPECT_EQ(
      first_issue("[protocol]\nkind = \"quasistatic\"\nstress_start = 2\nstress_end = 1\n").key,
      "protocol.stress_end");
  EXPECT_EQ(first_issue("[particles]\ncohesion_force = 0\n").key, "particles.cohesion_force");
}

TEST(Scenario, HelpListsEveryKeyWithItsDefault) {
  const std::string help = describe_scenario_keys();
  const Scenario defaults;
  for (const auto& k : scenario_keys()) {
    EXPECT_NE(help.find("  " + k.path + " = " + k.write(defaults)), std::string::npos) << k.path;
  }
}

// The command line: `compacta check` exits 0 on a valid file and 2 with "file:line: key" on a
// bad one; `compacta --help` prints every key.
int run_command(const std::string& args, std::string& output) {
  // One file per test: ctest runs the tests of this file in parallel processes.
  const std::string out_file = testing::TempDir() + "/cmd_out_" +
                               testing::UnitTest::GetInstance()->current_test_info()->name() +
                               ".txt";
  const int rc =
      std::system((std::string(COMPACTA_EXE) + " " + args + " >" + out_file + " 2>&1").c_str());
  std::ifstream in(out_file);
  output.assign(std::istreambuf_iterator<char>(in), {});
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(CommandLine, CheckExitsTwoNamingFileLineAndKey) {
  const fs::path dir = fs::path(testing::TempDir()) / "cli_check";
  fs::create_directories(dir);
  {
    std::ofstream(dir / "good.toml") << "[packing]\ncount = 10\n";
    std::ofstream(dir / "bad.toml") << "[packing]\ncount = 10\n[solver]\ntolerance = 7\n";
  }
  std::string out;
  EXPECT_EQ(run_command("check " + (dir / "good.toml").string(), out), 0) << out;
  EXPECT_EQ(run_command("check " + (dir / "bad.toml").string(), out), 2) << out;
  EXPECT_NE(out.find("bad.toml:4: solver.tolerance"), std::string::npos) << out;
  EXPECT_EQ(run_command("check " + (dir / "missing.toml").string(), out), 2) << out;
  EXPECT_EQ(
      run_command("run " + (dir / "bad.toml").string() + " --out " + (dir / "never").string(), out),
      2);
  EXPECT_FALSE(fs::exists(dir / "never"));  // nothing is run or created
}

TEST(CommandLine, HelpListsEveryScenarioKey) {
  std::string out;
  EXPECT_EQ(run_command("--help", out), 0);
  for (const auto& k : scenario_keys()) EXPECT_NE(out.find(k.path), std::string::npos) << k.path;
  EXPECT_EQ(run_command("run --help", out), 0);
  EXPECT_NE(out.find("protocol.rest_time"), std::string::npos);
}

}  // namespace
}  // namespace compacta
