// When a run writes what (docs/formats.md, [output]): the intervals of the scenario in time
// turned into step counts, so that every output falls on the same steps in a run and in its
// resumed continuation.
#pragma once

#include <cstdint>

#include "scenario.hpp"

namespace compacta {

struct OutputSchedule {
  // Every so many steps; 0: never.
  std::uint64_t series = 0;
  std::uint64_t profile = 0;
  std::uint64_t vtk = 0;
  std::uint64_t png = 0;
  std::uint64_t checkpoint = 0;

  explicit OutputSchedule(const Scenario& s);

  static bool due(std::uint64_t every, std::uint64_t step) {
    return every != 0 && step % every == 0;
  }
};

}  // namespace compacta
