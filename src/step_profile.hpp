// Optional clocks on the stages of World::step (step.cpp), the counterpart of Box2D's b2Profile:
// a World given a StepProfile (World::set_profile) adds the seconds of each stage to it, and
// records what stage 5b did. Without one, no clock is read and the step is the same code.
#pragma once

#include <chrono>
#include <cstdint>

namespace compacta {

struct StepProfile {
  // Seconds spent in each stage, summed over the steps since the last reset.
  double integrate = 0.0;   // stages 1 and 6: free velocities, positions
  double search = 0.0;      // stage 2: candidate pairs
  double contacts = 0.0;    // stage 3: persistent contacts, frames, Delassus blocks
  double warm_start = 0.0;  // stage 4
  double solve = 0.0;       // stage 5: the solve over all rows
  // Stage 5b: the check for pairs the solved velocities close, their rows, the solves resumed
  // around them and, if rows were added to a converged solve, the solve over all rows again.
  double resolve = 0.0;
  double store = 0.0;  // stage 7: forces kept, necks formed on contact
  double total() const {
    return integrate + search + contacts + warm_start + solve + resolve + store;
  }
  // Stage 5b of the last step.
  struct Resolve {
    int rounds = 0;           // rounds that added rows (at most 64)
    std::uint32_t added = 0;  // rows added
    int sweeps = 0;           // sweeps of the resumed solves and of the final solve
    bool full_solve = false;  // the solve over all rows ran again
  } last_resolve;
};

// Laps a steady clock into the stage fields of a StepProfile; without a profile it reads no
// clock and does nothing.
class StageClock {
 public:
  explicit StageClock(StepProfile* profile) : profile_(profile) {
    if (profile_ != nullptr) last_ = Clock::now();
  }
  void lap(double StepProfile::*stage) {
    if (profile_ == nullptr) return;
    const auto now = Clock::now();
    profile_->*stage += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  StepProfile* profile_;
  Clock::time_point last_{};
};

}  // namespace compacta
