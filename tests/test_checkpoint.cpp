// Checkpoints are never trusted blindly (docs/formats.md, "Checkpoints and resume"): a
// truncated, bit-flipped or inconsistent checkpoint.bin is refused with exit status 2 and the
// folder is left as it was; it never crashes, never resumes to a different result.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "checkpoint.hpp"
#include "run_support.hpp"
#include "runner.hpp"
#include "scenario_io.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

using testing_support::read_file;

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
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
  s.output.png = false;
  return s;
}

RunOptions options(const fs::path& dir) {
  RunOptions o;
  o.out_dir = dir.string();
  o.quiet = true;
  return o;
}

// A run folder stopped (as if killed) after 120 steps: its checkpoint is from step 100.
fs::path interrupted_run(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("checkpoint_" + name);
  fs::remove_all(dir);
  RunOptions o = options(dir);
  o.abort_after_steps = 120;
  EXPECT_EQ(run_scenario(small_scenario(), o), kRunAborted);
  return dir;
}

int resume(const fs::path& dir) {
  RunOptions o = options(dir);
  o.resume = true;
  return run_in_folder(o);
}

TEST(Checkpoint, AnIntactCheckpointResumesToTheEnd) {
  const fs::path dir = interrupted_run("intact");
  EXPECT_EQ(resume(dir), kRunOk);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
}

TEST(Checkpoint, EveryFlippedBitIsRefusedAndLeavesTheFolderAsItWas) {
  const fs::path dir = interrupted_run("flips");
  const std::string good = read_file(dir / "checkpoint.bin");
  const std::string series = read_file(dir / "series.csv");
  ASSERT_GT(good.size(), 1000u);
  // 97 positions spread over the whole file (header, run state, frame times, bodies,
  // contacts, statistics), one bit each.
  int refused = 0;
  for (int k = 0; k < 97; ++k) {
    const std::size_t at = (good.size() - 1) * static_cast<std::size_t>(k) / 96;
    std::string bad = good;
    bad[at] = static_cast<char>(bad[at] ^ (1 << (k % 8)));
    write_file(dir / "checkpoint.bin", bad);
    refused += resume(dir) == kRunBadInput;
    EXPECT_EQ(read_file(dir / "series.csv"), series) << "byte " << at;
    EXPECT_FALSE(fs::exists(dir / "summary.json")) << "byte " << at;
  }
  EXPECT_EQ(refused, 97);
  write_file(dir / "checkpoint.bin", good);
  EXPECT_EQ(resume(dir), kRunOk);
}

TEST(Checkpoint, ATruncatedOrExtendedCheckpointIsRefused) {
  const fs::path dir = interrupted_run("truncated");
  const std::string good = read_file(dir / "checkpoint.bin");
  for (const std::size_t keep :
       {std::size_t{0}, std::size_t{7}, std::size_t{30}, good.size() / 2, good.size() - 1}) {
    write_file(dir / "checkpoint.bin", good.substr(0, keep));
    EXPECT_EQ(resume(dir), kRunBadInput) << keep;
  }
  write_file(dir / "checkpoint.bin", good + "x");
  EXPECT_EQ(resume(dir), kRunBadInput);
}

// The checkpoint decoded, changed by `edit`, and sealed again with a valid checksum: what a
// checksum cannot catch, the validation must.
template <class F>
void reseal(const fs::path& dir, F edit) {
  Checkpoint c = decode_checkpoint(read_file(dir / "checkpoint.bin"));
  edit(c);
  write_file(dir / "checkpoint.bin", encode_checkpoint(c));
}

TEST(Checkpoint, RecordedFileSizesBeyondTheFilesAreRefusedNotGrown) {
  const fs::path dir = interrupted_run("sizes");
  const auto before = fs::file_size(dir / "series.csv");
  reseal(dir, [](Checkpoint& c) { c.run.series_bytes = 10'000'000'000ull; });
  EXPECT_EQ(resume(dir), kRunBadInput);
  EXPECT_EQ(fs::file_size(dir / "series.csv"), before);
}

TEST(Checkpoint, AHugeFrameCountIsRefusedWithoutAllocatingIt) {
  const fs::path dir = interrupted_run("frames");
  std::string bytes = read_file(dir / "checkpoint.bin");
  Checkpoint c = decode_checkpoint(bytes);
  c.run.vtk_frames = 1 << 30;
  write_file(dir / "checkpoint.bin", encode_checkpoint(c));
  EXPECT_EQ(resume(dir), kRunBadInput);
}

TEST(Checkpoint, BodyIndicesOfFloorAndPistonMustNameAWallAndThePiston) {
  const fs::path dir = interrupted_run("indices");
  const std::string good = read_file(dir / "checkpoint.bin");
  reseal(dir, [](Checkpoint& c) { c.run.piston = 1'000'000; });
  EXPECT_EQ(resume(dir), kRunBadInput);
  write_file(dir / "checkpoint.bin", good);
  reseal(dir, [](Checkpoint& c) { std::swap(c.run.piston, c.run.floor); });
  EXPECT_EQ(resume(dir), kRunBadInput);
  write_file(dir / "checkpoint.bin", good);
  reseal(dir, [](Checkpoint& c) { c.run.finished = 7; });
  EXPECT_EQ(resume(dir), kRunBadInput);
}

TEST(Checkpoint, AnEditedScenarioIsNotResumedWithAnotherRunsCheckpoint) {
  const fs::path dir = interrupted_run("scenario");
  Scenario s = small_scenario();
  s.protocol.stress = 2.0;
  write_file(dir / "scenario.toml", write_scenario(s));
  EXPECT_EQ(resume(dir), kRunBadInput);
}

TEST(Checkpoint, OtherFormatVersionsAreRefusedByName) {
  const fs::path dir = interrupted_run("version");
  std::string bytes = read_file(dir / "checkpoint.bin");
  const std::uint32_t other = kCheckpointVersion + 1;
  std::memcpy(bytes.data() + 8, &other, sizeof other);
  EXPECT_THROW(
      {
        try {
          decode_checkpoint(bytes);
        } catch (const CheckpointError& e) {
          EXPECT_NE(std::string(e.what()).find("version"), std::string::npos) << e.what();
          throw;
        }
      },
      CheckpointError);
}

TEST(Checkpoint, TheCommandLineExitsTwoOnACorruptCheckpoint) {
  const fs::path dir = interrupted_run("cli");
  std::string bytes = read_file(dir / "checkpoint.bin");
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  write_file(dir / "checkpoint.bin", bytes);
  const std::string cmd =
      std::string(COMPACTA_EXE) + " run --resume " + dir.string() + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc));
  EXPECT_EQ(WEXITSTATUS(rc), 2);
}

}  // namespace
}  // namespace compacta
