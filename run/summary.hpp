// summary.json of a run folder (docs/formats.md): how the run ended, its solver statistics and
// its final state, written atomically.
#pragma once

#include <filesystem>

#include "run_state.hpp"
#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

// `status`: "finished", "time_limit" or "diverged"; `wall_seconds`: the run's wall time over
// all its sessions.
void write_summary(const std::filesystem::path& dir, const World& world,
                   const scenes::CompactionBox& box, const Scenario& s, const RunState& state,
                   double nu_max, const char* status, double wall_seconds);

}  // namespace compacta
