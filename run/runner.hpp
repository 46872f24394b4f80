// One compaction run: build the packing, drive the piston by the protocol, write the outputs,
// survive interruptions (checkpoints, --resume).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "scenario.hpp"

namespace compacta {

class World;

// What an observer of a run (RunOptions::on_step, the Python module's callbacks) sees after each
// step, its outputs written.
struct RunStep {
  std::uint64_t step = 0;            // steps since the run began [1]
  double time = 0.0;                 // [time]
  std::uint32_t floor = 0;           // body index of the floor
  std::uint32_t piston = 0;          // body index of the piston
  double sigma_tilde_applied = 0.0;  // σ̃ = σ r/F_c the protocol applies now [1]
  int level = 0;                     // quasi-static level
  bool last = false;                 // the protocol has ended: no step follows
};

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
  // Called after every step with the world and the step's report; the world is only to be
  // read. Returning false stops the run there as abort_after_steps does (kRunAborted, the
  // folder resumable). An exception thrown by it leaves run_scenario unchanged.
  std::function<bool(const World&, const RunStep&)> on_step;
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
