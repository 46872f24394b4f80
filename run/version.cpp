// The version string recorded in every run's outputs.
#include "version.hpp"

namespace compacta {
const char* version() {
  return "0.1.0";
}
}  // namespace compacta
