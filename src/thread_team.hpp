// The threads of the parallel solver (solver_strips.cpp): a team of workers kept by the thread
// that steps a World, and the barrier between the phases of a sweep.
//
// Why not OpenMP: the barriers come every few tens of microseconds (up to four per sweep), and on a
// shared machine a barrier that spins for long, as OpenMP runtimes do by default, takes the core
// from the thread it waits for. This barrier spins for a few microseconds, then sleeps on a
// condition variable; with more threads than cores it never spins.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace compacta {

// A counter that threads wait on to change: spin first (if asked), then sleep. Changes are made
// under the mutex, so no wake-up is lost.
class Signal {
 public:
  std::uint32_t value() const { return value_.load(std::memory_order_acquire); }
  void bump();
  void wait_for_change(std::uint32_t seen, bool spin);

 private:
  std::atomic<std::uint32_t> value_{0};
  std::mutex mutex_;
  std::condition_variable changed_;
};

class SpinBarrier {
 public:
  void reset(int count, bool spin) {
    count_ = count;
    spin_ = spin;
  }
  // Returns when all `count` threads have arrived.
  void arrive_and_wait();

 private:
  int count_ = 1;
  bool spin_ = true;
  std::atomic<int> arrived_{0};
  Signal generation_;
};

class ThreadTeam {
 public:
  ThreadTeam() = default;
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;
  ~ThreadTeam();

  // Runs job(t) for t = 0 … threads − 1, t = 0 on the calling thread; returns when all are done.
  // barrier() inside the job synchronises the `threads` participants. Workers not taking part
  // stay asleep.
  void run(int threads, const std::function<void(int)>& job);
  void barrier() { barrier_.arrive_and_wait(); }

 private:
  struct alignas(64) Slot {
    Signal go;  // bumped to start a job on this worker
  };
  void work(int t, Signal& go);

  std::vector<std::unique_ptr<Slot>> slots_;  // slot t − 1 for worker t
  std::vector<std::thread> workers_;
  const std::function<void(int)>* job_ = nullptr;
  std::atomic<bool> stop_{false};
  SpinBarrier barrier_;
  SpinBarrier done_;
};

}  // namespace compacta
