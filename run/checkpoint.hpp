// checkpoint.bin (docs/formats.md, "Checkpoints and resume"): a versioned container whose
// payload carries a checksum, holding the run's own state and the World's complete state.
// Reading trusts nothing: a file that is truncated, altered or inconsistent with the run
// folder is refused with CheckpointError, never used.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "run_state.hpp"
#include "world.hpp"

namespace compacta {

// A checkpoint that cannot be used: corrupt, of another version, or not this folder's.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t kCheckpointVersion = 3;

struct Checkpoint {
  std::uint64_t scenario_hash = 0;  // of the resolved scenario the run was started with
  RunState run;
  double nu_max = 0.0;
  std::vector<double> vtk_times;  // times of the ParaView frames written so far
  std::string world_state;        // World::write_state
};

// FNV-1a, 64 bits: the checksum of the payload and the hash of the resolved scenario.
std::uint64_t fnv1a(std::string_view bytes);

// The file's bytes: header (magic, version, payload size, checksum), then the payload.
std::string encode_checkpoint(const Checkpoint& c);

// Checks the header, the size, the checksum and the run state's counts and flags; throws
// CheckpointError naming what is wrong.
Checkpoint decode_checkpoint(std::string_view bytes);

// Builds `world` from the checkpoint's World state and checks the run state against it (body
// indices of floor and piston, frame counts); throws CheckpointError.
void restore_world(const Checkpoint& c, World& world);

}  // namespace compacta
