#include "thread_team.hpp"

namespace compacta {

namespace {

// Spinning before sleeping, some 10–30 µs of plain loads: a barrier that falls asleep costs a
// wake-up and leaves the threads out of step, a longer spin takes the core from other work.
// Measured on the shared 2-core VM (docs/performance.md): a yield in the loop hands the core
// to another process for a time slice, and both cost milliseconds per barrier.
constexpr int kSpins = 20000;

// No pause instruction: in a virtual machine a pause loop can make the hypervisor take the
// virtual CPU away (pause-loop exiting), which stalls a barrier for milliseconds.
inline void relax() {
  std::atomic_signal_fence(std::memory_order_seq_cst);
}

}  // namespace

void Signal::bump() {
  {
    const std::lock_guard lock(mutex_);
    value_.fetch_add(1, std::memory_order_release);
  }
  changed_.notify_all();
}

void Signal::wait_for_change(std::uint32_t seen, bool spin) {
  for (int k = 0; spin && k < kSpins; ++k) {
    if (value() != seen) return;
    relax();
  }
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return value() != seen; });
}

void SpinBarrier::arrive_and_wait() {
  const std::uint32_t generation = generation_.value();
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == count_) {
    arrived_.store(0, std::memory_order_relaxed);
    generation_.bump();
    return;
  }
  generation_.wait_for_change(generation, spin_);
}

ThreadTeam::~ThreadTeam() {
  stop_.store(true, std::memory_order_release);
  for (auto& s : slots_) s->go.bump();
  for (auto& w : workers_) w.join();
}

void ThreadTeam::run(int threads, const std::function<void(int)>& job) {
  if (threads <= 1) {
    job(0);
    return;
  }
  while (static_cast<int>(workers_.size()) < threads - 1) {
    const int t = static_cast<int>(workers_.size()) + 1;
    slots_.push_back(std::make_unique<Slot>());
    workers_.emplace_back([this, t, slot = slots_.back().get()] { work(t, slot->go); });
  }
  // With more threads than cores a spinning thread only delays the others.
  const bool spin = threads <= static_cast<int>(std::thread::hardware_concurrency());
  job_ = &job;
  barrier_.reset(threads, spin);
  done_.reset(threads, spin);
  for (int t = 1; t < threads; ++t) {
    slots_[t - 1]->go.bump();  // publishes job_ and the counts
  }
  job(0);
  done_.arrive_and_wait();
}

void ThreadTeam::work(int t, Signal& go) {
  std::uint32_t seen = 0;
  for (;;) {
    go.wait_for_change(seen, false);
    seen = go.value();
    if (stop_.load(std::memory_order_acquire)) return;
    (*job_)(t);
    done_.arrive_and_wait();
  }
}

}  // namespace compacta
