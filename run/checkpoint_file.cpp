#include "checkpoint_file.hpp"

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>

#include "output_files.hpp"
#include "packing_setup.hpp"
#include "scenario_io.hpp"

namespace compacta {

namespace fs = std::filesystem;

void write_checkpoint_file(const fs::path& dir, const Scenario& s, const World& world,
                           const RunState& state, double nu_max,
                           const std::vector<double>& vtk_times) {
  Checkpoint c;
  c.scenario_hash = fnv1a(write_scenario(s));
  c.run = state;
  c.nu_max = nu_max;
  c.vtk_times = vtk_times;
  std::ostringstream world_state(std::ios::binary);
  world.write_state(world_state);
  c.world_state = world_state.str();
  write_text_atomically(dir / "checkpoint.bin", encode_checkpoint(c));
}

ResumePoint read_checkpoint_file(const fs::path& dir, const Scenario& s) {
  const fs::path path = dir / "checkpoint.bin";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path.string() + ": cannot open");
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  ResumePoint r{.checkpoint = decode_checkpoint(bytes), .world = nullptr};
  const Checkpoint& c = r.checkpoint;
  if (c.scenario_hash != fnv1a(write_scenario(s))) {
    throw CheckpointError(
        "scenario.toml is not the scenario this checkpoint was written with (edited or "
        "corrupt)");
  }
  // A World with the scenario's settings, then its complete state from the checkpoint.
  r.world = std::make_unique<World>(world_settings(s, c.run.period_x));
  restore_world(c, *r.world);
  // The CSV files are cut back to the recorded sizes: they must be at least that long.
  const std::pair<const char*, std::uint64_t> files[] = {{"series.csv", c.run.series_bytes},
                                                         {"profiles.csv", c.run.profiles_bytes},
                                                         {"levels.csv", c.run.levels_bytes}};
  for (const auto& [name, bytes_recorded] : files) {
    std::error_code ec;
    const auto size = fs::file_size(dir / name, ec);
    if (ec || size < bytes_recorded) {
      throw CheckpointError(std::string(name) + " is missing or shorter than the checkpoint " +
                            "records (" + std::to_string(bytes_recorded) + " bytes)");
    }
  }
  return r;
}

}  // namespace compacta
