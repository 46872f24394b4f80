// `compacta check` refuses exactly what `compacta run` would (docs/formats.md, "Scenario
// files"): the packing is built and packing files are read, physically absurd values are
// refused, every message names FILE:LINE: KEY (a cross-key problem the line of one of its
// keys), the exit status is 2 and `run` creates no folder.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path work_dir() {
  const fs::path d = fs::path(testing::TempDir()) / "validation";
  fs::create_directories(d);
  return d;
}

// Exit status of `compacta ARGS`, its stdout and stderr in `output`.
int run_command(const std::string& args, const std::string& name, std::string& output) {
  const fs::path out = work_dir() / (name + ".out");
  const int rc =
      std::system((std::string(COMPACTA_EXE) + " " + args + " >" + out.string() + " 2>&1").c_str());
  std::ifstream in(out);
  output.assign(std::istreambuf_iterator<char>(in), {});
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

struct Case {
  std::string name;
  std::string toml;
  std::string expected;  // the start of the message: FILE:LINE: KEY
};

// Each case is refused by check and by run, with exit 2, naming the expected file, line and key.
void expect_refused(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    const fs::path file = work_dir() / (c.name + ".toml");
    std::ofstream(file) << c.toml;
    std::string out;
    EXPECT_EQ(run_command("check " + file.string(), c.name, out), 2) << c.name << ": " << out;
    EXPECT_NE(out.find(c.expected), std::string::npos) << c.name << ": " << out;
    const fs::path never = work_dir() / (c.name + "_run");
    fs::remove_all(never);
    EXPECT_EQ(run_command("run " + file.string() + " --out " + never.string(), c.name, out), 2)
        << c.name << ": " << out;
    EXPECT_FALSE(fs::exists(never)) << c.name;
  }
}

TEST(Validation, CheckRefusesThePackingsThatRunRefuses) {
  expect_refused({
      {"fractal0", "[packing]\nkind = \"fractal\"\nfractal_levels = 0\n",
       "fractal0.toml:3: packing.fractal_levels"},
      {"capture", "[packing]\ncapture_distance = 100\n",
       "capture.toml:2: packing.capture_distance"},
      {"aspect", "[packing]\ncount = 3\n[box]\naspect_ratio = 100\n",
       "aspect.toml:4: box.aspect_ratio"},
      {"tiny_dt", "[solver]\ntime_step = 1e-320\n", "tiny_dt.toml:2: solver.time_step"},
  });
}

TEST(Validation, CheckReadsThePackingFileAndNamesItsLine) {
  const fs::path d = work_dir();
  std::ofstream(d / "no_disk.csv") << "# period_x = 20\nx,y,radius\n";
  std::ofstream(d / "malformed.csv") << "# period_x = 20\nx,y,radius\n1,1,1\n3,1\n";
  std::ofstream(d / "below.csv") << "# period_x = 20\nx,y,radius\n1,1,1\n5,-3,1\n";
  auto file_case = [](const std::string& csv, const std::string& expected) {
    return Case{"file_" + csv, "[packing]\nkind = \"file\"\nfile = \"" + csv + ".csv\"\n",
                csv + ".csv:" + expected};
  };
  expect_refused({file_case("no_disk", "2: packing.file"),
                  file_case("malformed", "4: packing.file"),
                  file_case("below", "4: packing.file")});
}

TEST(Validation, PhysicallyAbsurdValuesAreRefused) {
  expect_refused({
      {"dt_long", "[solver]\ntime_step = 1e3\n", "dt_long.toml:2: solver.time_step"},
      {"dt_511", "[protocol]\nkind = \"vmin\"\n[solver]\ntime_step = 511\n",
       "dt_511.toml:4: solver.time_step"},
      {"dt_short", "[solver]\ntime_step = 1e-16\n", "dt_short.toml:2: solver.time_step"},
      {"tolerance", "[solver]\ntolerance = 1e-300\n", "tolerance.toml:2: solver.tolerance"},
      {"friction", "[particles]\nfriction = 1e308\n", "friction.toml:2: particles.friction"},
      {"gravity", "seed = 2\ngravity = 1e308\n", "gravity.toml:2: gravity"},
  });
}

TEST(Validation, ACrossKeyErrorNamesTheLineOfOneOfItsKeys) {
  expect_refused({
      {"levels", "[protocol]\nkind = \"quasistatic\"\nstress_start = 2\nstress_end = 1\n",
       "levels.toml:4: protocol.stress_end"},
      {"levels_start", "[protocol]\nkind = \"quasistatic\"\nstress_start = 20\n",
       "levels_start.toml:3: protocol.stress_end"},
  });
}

TEST(Validation, NoCohesionIsZeroForTheWallsAndRefusedWithItsReasonForTheParticles) {
  std::string help;
  ASSERT_EQ(run_command("--help", "help", help), 0);
  const auto particles = help.find("particles.cohesion_force");
  ASSERT_NE(particles, std::string::npos);
  EXPECT_EQ(help.substr(particles, 120).find("0: no cohesion"), std::string::npos)
      << help.substr(particles, 120);
  expect_refused(
      {{"no_fc", "[particles]\ncohesion_force = 0\n", "no_fc.toml:2: particles.cohesion_force"}});
  const fs::path ok = work_dir() / "wall_fc.toml";
  std::ofstream(ok) << "[floor]\ncohesion_force = 0\n";
  std::string out;
  EXPECT_EQ(run_command("check " + ok.string(), "wall_fc", out), 0) << out;
}

TEST(Validation, EveryExampleIsValid) {
  for (const auto& e : fs::directory_iterator(fs::path(COMPACTA_SOURCE_DIR) / "examples")) {
    std::string out;
    EXPECT_EQ(run_command("check " + e.path().string(), "example", out), 0) << out;
  }
}

}  // namespace
