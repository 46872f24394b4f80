// One compaction run: build the packing, drive the piston by the protocol, write the outputs,
// survive interruptions (checkpoints, --resume).
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include "scenario.hpp"

namespace compacta {

struct RunOptions {
  std::string out_dir;
  bool resume = false;
  bool progress = false;  // progress bar (a terminal); plain log lines otherwise
  bool quiet = false;     // no log lines at all (tests)
  // Tests: stop abruptly (as if killed) after this many steps, leaving the checkpoints. < 0: off.
  std::int64_t abort_after_steps = -1;
  // Tests: set one particle's horizontal velocity to fault_velocity (NaN by default) before
  // this step, to exercise the divergence handling. < 0: off.
  std::int64_t fault_at_step = -1;
  double fault_velocity = std::numeric_limits<double>::quiet_NaN();
};

// Exit status of a run.
enum RunStatus : int {
  kRunOk = 0,
  kRunFailed = 1,    // I/O or internal error
  kRunBadInput = 2,  // bad scenario, existing output folder
  kRunDiverged = 3,  // NaN or diverging solver: stopped, last good checkpoint kept
  kRunAborted = 4,   // abort_after_steps reached (tests)
};

// Runs a scenario into options.out_dir (which must not exist or be empty).
int run_scenario(const Scenario& scenario, const RunOptions& options);

// Continues the run in options.out_dir from its last checkpoint (options.resume must be set).
int run_in_folder(const RunOptions& options);

}  // namespace compacta
