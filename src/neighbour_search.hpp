// Stage 1 of the step: candidate pairs from a cell list (PHYSICS.md §2, "alert distance").
// O(N) per step: disks are bucketed by a counting sort into square cells of side at least
// 2 r_max + alert, so every pair within the alert distance lies in adjacent cells.
#pragma once

#include <cstdint>
#include <vector>

#include "bodies.hpp"

namespace compacta {

// A pair (i, j) whose gap is below the alert distance. For a disk pair i < j; for a wall pair i
// is the wall. shift_x is the periodic image offset added to x_j (0, +L_x or −L_x).
struct CandidatePair {
  std::uint32_t i = 0;
  std::uint32_t j = 0;
  double shift_x = 0.0;
};

struct NeighbourSearchSettings {
  double alert = 0.1;  // gap below which a pair is a candidate [length]
  bool periodic_x = false;
  double period_x = 0.0;
};

class NeighbourSearch {
 public:
  // Fills `out` with every candidate pair, sorted by (i, j): the order is a function of the
  // positions alone, which keeps the step deterministic.
  void find(const Bodies& bodies, const NeighbourSearchSettings& s,
            std::vector<CandidatePair>& out);

 private:
  // Scratch reused from step to step (no allocation in steady state).
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_of_;
  std::vector<std::uint32_t> sorted_;
};

}  // namespace compacta
