// The progress of a run as it goes: a bar on a terminal, plain log lines otherwise (a few
// seconds apart, so that a log file stays short), nothing when quiet.
#pragma once

#include <chrono>

#include "run_state.hpp"
#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

class ProgressLog {
 public:
  ProgressLog(bool quiet, bool bar) : quiet_(quiet), bar_(bar) {}

  // Prints the line when `force` or when the last one is old enough. The time to go is
  // extrapolated from the wall time since `since` and the fraction of the stage's max_time
  // done.
  void log(const World& world, const scenes::CompactionBox& box, const Scenario& s,
           const RunState& state, double nu_max, std::chrono::steady_clock::time_point since,
           bool force);

 private:
  bool quiet_;
  bool bar_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

}  // namespace compacta
