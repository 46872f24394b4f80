// Run folders (docs/formats.md, "Run folders"): one process at a time writes into a folder
// (run.lock), a folder stopped at any moment can be resumed or says what to do, and a run that
// says it has finished has its summary.json.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_support.hpp"
#include "runner.hpp"
#include "scenario_io.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  return testing_support::fresh_test_dir("folder_", name);
}

using testing_support::read_file;

nlohmann::json summary_without_wall_time(const fs::path& dir) {
  auto j = nlohmann::json::parse(read_file(dir / "summary.json"));
  j.erase("wall_time_s");
  return j;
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
  s.output.series_interval = 0.05;
  s.output.profile_interval = 0.5;
  s.output.profile_bins = 4;
  s.output.checkpoint_steps = 50;
  s.output.png = true;
  return s;
}

RunOptions options(const fs::path& dir, bool resume = false) {
  RunOptions o;
  o.out_dir = dir.string();
  o.quiet = true;
  o.resume = resume;
  return o;
}

int exit_status(const std::string& args) {
  const int rc = std::system((std::string(COMPACTA_EXE) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Holds DIR/run.lock as another compacta process would.
struct HeldLock {
  explicit HeldLock(const fs::path& dir) {
    fs::create_directories(dir);
    fd = open((dir / "run.lock").c_str(), O_RDWR | O_CREAT, 0644);
    EXPECT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  }
  ~HeldLock() { close(fd); }
  int fd = -1;
};

void expect_same_results(const fs::path& a, const fs::path& b) {
  for (const char* f : {"series.csv", "profiles.csv", "levels.csv", "particles.pvd",
                        "final_packing.csv", "scenario.toml"}) {
    EXPECT_EQ(read_file(a / f), read_file(b / f)) << f;
  }
  EXPECT_EQ(summary_without_wall_time(a), summary_without_wall_time(b));
}

TEST(RunFolder, ASecondRunIntoAFolderInUseIsRefusedAndWritesNothing) {
  const fs::path dir = fresh_dir("locked");
  const HeldLock other(dir);
  EXPECT_EQ(run_scenario(small_scenario(), options(dir)), kRunBadInput);
  EXPECT_FALSE(fs::exists(dir / "scenario.toml"));
  EXPECT_FALSE(fs::exists(dir / "series.csv"));
}

TEST(RunFolder, AResumeOfAFolderInUseIsRefusedAndChangesNothing) {
  const fs::path dir = fresh_dir("locked_resume");
  RunOptions o = options(dir);
  o.abort_after_steps = 80;
  ASSERT_EQ(run_scenario(small_scenario(), o), kRunAborted);
  const std::string series = read_file(dir / "series.csv");
  {
    const HeldLock other(dir);
    EXPECT_EQ(run_in_folder(options(dir, true)), kRunBadInput);
    EXPECT_EQ(exit_status("run --resume " + dir.string()), 2);
    EXPECT_EQ(read_file(dir / "series.csv"), series);
  }
  EXPECT_EQ(run_in_folder(options(dir, true)), kRunOk);  // the lock is released with its holder
}

TEST(RunFolder, AFolderStoppedBeforeItsFirstCheckpointResumesFromItsScenario) {
  // Killed while initial.png rendered: scenario.toml and the first rows are there, no
  // checkpoint.bin. --resume starts again from the resolved scenario, to the same bits.
  const fs::path whole = fresh_dir("early_whole");
  const fs::path cut = fresh_dir("early_cut");
  ASSERT_EQ(run_scenario(small_scenario(), options(whole)), kRunOk);
  fs::create_directories(cut);
  fs::copy_file(whole / "scenario.toml", cut / "scenario.toml");
  const std::string series = read_file(whole / "series.csv");
  std::ofstream(cut / "series.csv") << series.substr(0, series.find('\n') + 1);
  std::ofstream(cut / "initial.png") << read_file(whole / "initial.png").substr(0, 100);
  std::ofstream(cut / "initial.png.tmp") << "partial";
  EXPECT_EQ(run_in_folder(options(cut, true)), kRunOk);
  expect_same_results(whole, cut);
}

TEST(RunFolder, AFolderStoppedBeforeItsScenarioCountsAsEmpty) {
  const fs::path dir = fresh_dir("only_lock");
  fs::create_directories(dir);
  std::ofstream(dir / "run.lock");
  std::ofstream(dir / "scenario.toml.tmp") << "seed = ";
  // --resume says what to do (exit 2), and a fresh run into it is accepted.
  EXPECT_EQ(run_in_folder(options(dir, true)), kRunBadInput);
  EXPECT_EQ(run_scenario(small_scenario(), options(dir)), kRunOk);
}

TEST(RunFolder, AFinishedRunHasItsSummaryEvenIfItWasLostAfterTheFinalCheckpoint) {
  const fs::path dir = fresh_dir("finished");
  ASSERT_EQ(run_scenario(small_scenario(), options(dir)), kRunOk);
  const auto expected = summary_without_wall_time(dir);
  fs::remove(dir / "summary.json");  // as if killed between the final checkpoint and summary
  EXPECT_EQ(run_in_folder(options(dir, true)), kRunOk);
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(summary_without_wall_time(dir), expected);
}

TEST(RunFolder, ARunFromAPackingFileResumesFromItsFolder) {
  // scenario.toml names the packing file by its absolute path, so it reads back from the run
  // folder (a relative path would be relative to the folder).
  const fs::path first = fresh_dir("packing_source");
  ASSERT_EQ(run_scenario(small_scenario(), options(first)), kRunOk);
  const fs::path inputs = fresh_dir("packing_inputs");
  fs::create_directories(inputs);
  fs::copy_file(first / "final_packing.csv", inputs / "deposit.csv");
  Scenario s = small_scenario();
  s.packing.kind = PackingKind::file;
  s.packing.file = "deposit.csv";
  std::ofstream(inputs / "from_file.toml") << write_scenario(s);
  const fs::path dir = fresh_dir("packing_run");
  RunOptions o = options(dir);
  // Early: the packing read back is the first run's resting state, which the settled rest rule
  // recognises after its first window.
  o.abort_after_steps = 5;
  ASSERT_EQ(run_scenario(read_scenario((inputs / "from_file.toml").string()), o), kRunAborted);
  EXPECT_EQ(run_in_folder(options(dir, true)), kRunOk);
}

TEST(RunFolder, OutNamingAFileIsBadInput) {
  const fs::path file = fresh_dir("a_file");
  std::ofstream(file) << "not a folder";
  const fs::path scenario = fresh_dir("a_file_scenario.toml");
  std::ofstream(scenario) << write_scenario(small_scenario());
  EXPECT_EQ(exit_status("run " + scenario.string() + " --out " + file.string()), 2);
  EXPECT_EQ(read_file(file), "not a folder");
}

}  // namespace
}  // namespace compacta
