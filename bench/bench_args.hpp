// Command-line parsing shared by the benchmark programs: `--key value` pairs, nothing else.
#pragma once

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "settings.hpp"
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
  SolverMethod method(SolverMethod fallback) const {
    const char* v = find("--method");
    if (!v) return fallback;
    if (!std::strcmp(v, "sequential")) return SolverMethod::sequential;
    if (!std::strcmp(v, "strips")) return SolverMethod::strips;
    throw std::invalid_argument(std::string("unknown --method ") + v);
  }
  SweepOrder order(SweepOrder fallback) const {
    const char* v = find("--order");
    if (!v) return fallback;
    if (!std::strcmp(v, "random_each_sweep")) return SweepOrder::random_each_sweep;
    if (!std::strcmp(v, "random_each_step")) return SweepOrder::random_each_step;
    if (!std::strcmp(v, "fixed")) return SweepOrder::fixed;
    if (!std::strcmp(v, "symmetric_y")) return SweepOrder::symmetric_y;
    throw std::invalid_argument(std::string("unknown --order ") + v);
  }
  SolverAcceleration acceleration(SolverAcceleration fallback) const {
    const char* v = find("--acceleration");
    if (!v) return fallback;
    if (!std::strcmp(v, "none")) return SolverAcceleration::none;
    if (!std::strcmp(v, "anderson")) return SolverAcceleration::anderson;
    if (!std::strcmp(v, "tresca")) return SolverAcceleration::tresca;
    if (!std::strcmp(v, "mprgp")) return SolverAcceleration::mprgp;
    if (!std::strcmp(v, "newton")) return SolverAcceleration::newton;
    throw std::invalid_argument(std::string("unknown --acceleration ") + v);
  }

 private:
  int argc_;
  char** argv_;
};

inline const char* method_name(SolverMethod m) {
  return m == SolverMethod::strips ? "strips" : "sequential";
}

inline const char* order_name(SweepOrder o) {
  switch (o) {
    case SweepOrder::random_each_sweep:
      return "random_each_sweep";
    case SweepOrder::random_each_step:
      return "random_each_step";
    case SweepOrder::fixed:
      return "fixed";
    case SweepOrder::symmetric_y:
      return "symmetric_y";
  }
  return "?";
}

// The scene flags every shock benchmark takes, each defaulting to what `bs` holds:
// --sigma σ̃, --count N, --period L_x, --mu μ, --mu-r μ_r, --rolling-law load|neck.
inline void read_shock_scene(const Args& args, ShockBenchSettings& bs) {
  bs.stress_tilde = args.real("--sigma", bs.stress_tilde);
  bs.count = args.integer("--count", bs.count);
  bs.period_x = args.real("--period", bs.period_x);
  bs.friction = args.real("--mu", bs.friction);
  bs.rolling_friction = args.real("--mu-r", bs.rolling_friction);
  if (const char* v = args.find("--rolling-law")) {
    const std::string law = v;
    if (law != "load" && law != "neck") throw std::invalid_argument("unknown --rolling-law " + law);
    bs.rolling_law = law == "neck" ? RollingLaw::neck : RollingLaw::load;
  }
}

}  // namespace compacta::bench
