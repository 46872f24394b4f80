// Command-line parsing shared by the benchmark programs: `--key value` pairs, nothing else.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <string>

#include "settings.hpp"
#include "settings_fields.hpp"
#include "shock_scene.hpp"

namespace compacta::bench {

class Args {
 public:
  Args(int argc, char** argv) : argc_(argc), argv_(argv) {}

  const char* find(const char* key) const {
    for (int a = 1; a + 1 < argc_; ++a) {
      if (!std::strcmp(argv_[a], key)) return argv_[a + 1];
    }
    return nullptr;
  }
  bool flag(const char* key) const {
    for (int a = 1; a < argc_; ++a) {
      if (!std::strcmp(argv_[a], key)) return true;
    }
    return false;
  }
  double real(const char* key, double fallback) const {
    const char* v = find(key);
    return v ? std::strtod(v, nullptr) : fallback;
  }
  int integer(const char* key, int fallback) const {
    const char* v = find(key);
    return v ? std::atoi(v) : fallback;
  }
  // An enum flag by its settings name (settings_fields.hpp EnumNames): --key name.
  template <class E>
  E choice(const char* key, E fallback) const {
    const char* v = find(key);
    if (!v) return fallback;
    const auto& names = EnumNames<E>::names;
    for (std::size_t i = 0; i < std::size(names); ++i) {
      if (!std::strcmp(v, names[i])) return static_cast<E>(i);
    }
    throw std::invalid_argument(std::string("unknown ") + key + " " + v);
  }
  SolverMethod method(SolverMethod fallback) const { return choice("--method", fallback); }
  SweepOrder order(SweepOrder fallback) const { return choice("--order", fallback); }
  SolverAcceleration acceleration(SolverAcceleration fallback) const {
    return choice("--acceleration", fallback);
  }

 private:
  int argc_;
  char** argv_;
};

// The scene flags every shock benchmark takes, each defaulting to what `bs` holds:
// --sigma σ̃, --count N, --period L_x, --mu μ, --mu-r μ_r, --rolling-law load|neck.
inline void read_shock_scene(const Args& args, ShockBenchSettings& bs) {
  bs.stress_tilde = args.real("--sigma", bs.stress_tilde);
  bs.count = args.integer("--count", bs.count);
  bs.period_x = args.real("--period", bs.period_x);
  bs.friction = args.real("--mu", bs.friction);
  bs.rolling_friction = args.real("--mu-r", bs.rolling_friction);
  bs.rolling_law = args.choice("--rolling-law", bs.rolling_law);
}

}  // namespace compacta::bench
