// checkpoint.bin in a run folder (docs/formats.md, "Checkpoints and resume"): what a run
// stores to be resumed, and reading it back against the folder (checkpoint.hpp holds the
// format).
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "checkpoint.hpp"
#include "run_state.hpp"
#include "scenario.hpp"
#include "world.hpp"

namespace compacta {

// Writes dir/checkpoint.bin atomically: the run's state, the World's state, and the hash of
// the resolved scenario `s` the run was started with.
void write_checkpoint_file(const std::filesystem::path& dir, const Scenario& s, const World& world,
                           const RunState& state, double nu_max,
                           const std::vector<double>& vtk_times);

struct ResumePoint {
  Checkpoint checkpoint;  // its world_state already restored into `world`
  std::unique_ptr<World> world;
};

// Reads dir/checkpoint.bin of the run of `s` and rebuilds its World. Refuses (CheckpointError)
// a file that does not decode, a checkpoint of another scenario, and CSV files shorter than
// it records (the resumed run cuts them back to those sizes).
ResumePoint read_checkpoint_file(const std::filesystem::path& dir, const Scenario& s);

}  // namespace compacta
