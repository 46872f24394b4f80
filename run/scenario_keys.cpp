#include "scenario_keys.hpp"

#include <toml++/toml.h>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <string_view>
#include <utility>

#include "settings_fields.hpp"

namespace compacta {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string format_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string range_text(double lo, double hi, bool lo_open) {
  std::string s = lo_open ? "(" : "[";
  s += format_double(lo) + ", " + (hi == kInf ? std::string("inf") : format_double(hi)) + "]";
  return s;
}

template <class F>
ScenarioKey real(std::string path, std::string unit, std::string help, F ref, double lo = 0.0,
                 double hi = kInf, bool lo_open = false) {
  ScenarioKey k{std::move(path), "float", std::move(unit), std::move(help), {}, {}};
  k.read = [=](Scenario& s, const toml::node& n) -> std::string {
    double v;
    if (auto f = n.value_exact<double>()) {
      v = *f;
    } else if (auto i = n.value_exact<std::int64_t>()) {
      v = static_cast<double>(*i);
    } else {
      return "expected a number";
    }
    if (!std::isfinite(v) || v < lo || v > hi || (lo_open && v == lo)) {
      return "value " + format_double(v) + " out of range " + range_text(lo, hi, lo_open);
    }
    ref(s) = v;
    return "";
  };
  k.write = [=](const Scenario& s) { return format_double(ref(const_cast<Scenario&>(s))); };
  return k;
}

template <class T, class F>
ScenarioKey integer(std::string path, std::string unit, std::string help, F ref, double lo,
                    double hi) {
  ScenarioKey k{std::move(path), "integer", std::move(unit), std::move(help), {}, {}};
  k.read = [=](Scenario& s, const toml::node& n) -> std::string {
    auto i = n.value_exact<std::int64_t>();
    if (!i) return "expected an integer";
    if (static_cast<double>(*i) < lo || static_cast<double>(*i) > hi) {
      return "value " + std::to_string(*i) + " out of range " + range_text(lo, hi, false);
    }
    ref(s) = static_cast<T>(*i);
    return "";
  };
  k.write = [=](const Scenario& s) { return std::to_string(ref(const_cast<Scenario&>(s))); };
  return k;
}

template <class F>
ScenarioKey boolean(std::string path, std::string help, F ref) {
  ScenarioKey k{std::move(path), "boolean", "-", std::move(help), {}, {}};
  k.read = [=](Scenario& s, const toml::node& n) -> std::string {
    auto b = n.value_exact<bool>();
    if (!b) return "expected true or false";
    ref(s) = *b;
    return "";
  };
  k.write = [=](const Scenario& s) {
    return std::string(ref(const_cast<Scenario&>(s)) ? "true" : "false");
  };
  return k;
}

std::string quote(const std::string& v) {
  std::string q = "\"";
  for (const char c : v) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

template <class F>
ScenarioKey text(std::string path, std::string help, F ref) {
  ScenarioKey k{std::move(path), "string", "-", std::move(help), {}, {}};
  k.read = [=](Scenario& s, const toml::node& n) -> std::string {
    auto v = n.value_exact<std::string>();
    if (!v) return "expected a string";
    ref(s) = *v;
    return "";
  };
  k.write = [=](const Scenario& s) { return quote(ref(const_cast<Scenario&>(s))); };
  return k;
}

template <class E, class F>
ScenarioKey choice(std::string path, std::string help, F ref,
                   std::vector<std::pair<std::string, E>> options) {
  std::string names;
  for (const auto& o : options) names += (names.empty() ? "" : "|") + o.first;
  ScenarioKey k{std::move(path), "one of " + names, "-", std::move(help), {}, {}};
  k.read = [=](Scenario& s, const toml::node& n) -> std::string {
    auto v = n.value_exact<std::string>();
    if (!v) return "expected a string, one of " + names;
    for (const auto& o : options) {
      if (o.first == *v) {
        ref(s) = o.second;
        return "";
      }
    }
    return "unknown value \"" + *v + "\", expected one of " + names;
  };
  k.write = [=](const Scenario& s) {
    const E e = ref(const_cast<Scenario&>(s));
    for (const auto& o : options) {
      if (o.second == e) return quote(o.first);
    }
    return quote("?");
  };
  return k;
}

// The choices of an engine enum, by the names of settings_fields.hpp.
template <class E>
std::vector<std::pair<std::string, E>> options_of() {
  std::vector<std::pair<std::string, E>> options;
  for (std::size_t i = 0; i < std::size(EnumNames<E>::names); ++i) {
    options.emplace_back(EnumNames<E>::names[i], static_cast<E>(i));
  }
  return options;
}

// Meaning and range of an engine field (settings_fields.hpp), for the keys that set it as it is.
struct FieldText {
  std::string help;
  double lo = 0.0, hi = 0.0;
  bool lo_open = false;
};
template <class Tuple>
FieldText field_text(const Tuple& fields, std::string_view name) {
  FieldText t;
  std::apply(
      [&](const auto&... f) {
        ((name == f.name ? (t = FieldText{f.help, f.lo, f.hi, f.lo_open}, 0) : 0), ...);
      },
      fields);
  return t;
}

// The keys of one Material, under `prefix`.
template <class F>
void material_keys(std::vector<ScenarioKey>& keys, const std::string& prefix, F ref) {
  // μ and μ_r beyond 10⁴ are no physics (the contact sticks long before); the bound keeps
  // μ R_n finite.
  keys.push_back(real(
      prefix + ".friction", "1", "Coulomb friction coefficient mu",
      [=](Scenario& s) -> double& { return ref(s).friction; }, 0.0, 1e4));
  keys.push_back(real(
      prefix + ".rolling_friction", "1",
      "rolling friction coefficient mu_r (threshold mu_r rbar times the normal force of "
      "rolling_law)",
      [=](Scenario& s) -> double& { return ref(s).rolling_friction; }, 0.0, 1e4));
  const auto torsion = field_text(material_fields, "torsion_friction");
  keys.push_back(real(
      prefix + ".torsion_friction", "1", torsion.help,
      [=](Scenario& s) -> double& { return ref(s).torsion_friction; }, torsion.lo, torsion.hi));
  keys.push_back(choice<RollingLaw>(
      prefix + ".rolling_law",
      "normal force of the rolling threshold: load mu_r rbar (R_n + F_c), neck mu_r rbar "
      "min(R_n + F_c, F_c) on necked contacts only",
      [=](Scenario& s) -> RollingLaw& { return ref(s).rolling_law; }, options_of<RollingLaw>()));
  keys.push_back(real(prefix + ".cohesion_force", "force",
                      prefix == "particles"
                          ? "neck strength F_c (> 0: also the unit of sigma~ = sigma r / F_c)"
                          : "neck strength F_c (0: no cohesion)",
                      [=](Scenario& s) -> double& { return ref(s).cohesion_force; }));
  const auto range = field_text(material_fields, "cohesion_range");
  keys.push_back(real(
      prefix + ".cohesion_range", "length", range.help,
      [=](Scenario& s) -> double& { return ref(s).cohesion_range; }, range.lo, range.hi,
      range.lo_open));
}

std::vector<ScenarioKey> make_keys() {
  std::vector<ScenarioKey> k;
  k.push_back(integer<std::uint64_t>(
      "seed", "-", "seed of the packing and of the sweep order",
      [](Scenario& s) -> std::uint64_t& { return s.seed; }, 0, 9.0e15));
  k.push_back(integer<int>(
      "dimension", "1",
      "2: disks; 3: spheres, periodic in x and z with L_z = L_x, sigma~ = sigma r^2/F_c",
      [](Scenario& s) -> int& { return s.dimension; }, 2, 3));
  k.push_back(choice<PackingKind>("packing.kind", "initial packing",
                                  [](Scenario& s) -> PackingKind& { return s.packing.kind; },
                                  {{"ballistic", PackingKind::ballistic},
                                   {"fractal", PackingKind::fractal},
                                   {"file", PackingKind::file}}));
  k.push_back(integer<int>(
      "packing.count", "1", "number of disks N of a ballistic deposit",
      [](Scenario& s) -> int& { return s.packing.count; }, 1, 1e7));
  k.push_back(real(
      "packing.radius", "length", "disk radius r",
      [](Scenario& s) -> double& { return s.packing.radius; }, 0.0, kInf, true));
  k.push_back(real(
      "packing.density", "mass/length^2", "disk density rho",
      [](Scenario& s) -> double& { return s.packing.density; }, 0.0, kInf, true));
  k.push_back(real("packing.capture_distance", "length",
                   "capture distance r_capt of the ballistic deposit (looser deposits)",
                   [](Scenario& s) -> double& { return s.packing.capture_distance; }));
  k.push_back(integer<int>(
      "packing.fractal_levels", "1", "recursion depth k of the fractal packing (docs/packings.md)",
      [](Scenario& s) -> int& { return s.packing.fractal_levels; }, 0, 6));
  k.push_back(integer<int>(
      "packing.fractal_generator", "1",
      "fractal: sub-blocks per side of a level, g (3: Sierpinski carpet)",
      [](Scenario& s) -> int& { return s.packing.fractal_generator; }, 3, 16));
  k.push_back(integer<int>(
      "packing.fractal_base_block", "disks", "fractal: side b0 of the solid level-0 block",
      [](Scenario& s) -> int& { return s.packing.fractal_base_block; }, 1, 64));
  k.push_back(integer<int>(
      "packing.fractal_tiles_x", "1", "fractal: level-k blocks side by side",
      [](Scenario& s) -> int& { return s.packing.fractal_tiles_x; }, 1, 64));
  k.push_back(integer<int>(
      "packing.fractal_tiles_y", "1", "fractal: level-k blocks stacked",
      [](Scenario& s) -> int& { return s.packing.fractal_tiles_y; }, 1, 64));
  k.push_back(text("packing.file", "CSV packing for kind = \"file\" (relative to the scenario)",
                   [](Scenario& s) -> std::string& { return s.packing.file; }));
  material_keys(k, "particles", [](Scenario& s) -> Material& { return s.particles; });
  material_keys(k, "floor", [](Scenario& s) -> Material& { return s.floor; });
  material_keys(k, "piston_wall", [](Scenario& s) -> Material& { return s.piston_material; });
  k.push_back(real(
      "box.period_x", "length", "periodic box width L_x (unless aspect_ratio > 0)",
      [](Scenario& s) -> double& { return s.box.period_x; }, 0.0, kInf, true));
  k.push_back(real("box.aspect_ratio", "1",
                   "L_y/L_x of the initial deposit; > 0 derives L_x from N (0: use period_x)",
                   [](Scenario& s) -> double& { return s.box.aspect_ratio; }));
  k.push_back(real("piston.mass", "mass", "piston mass M_p (0: mass_ratio x particle mass)",
                   [](Scenario& s) -> double& { return s.piston.mass; }));
  k.push_back(real(
      "piston.mass_ratio", "1", "M_p as a multiple of the total particle mass",
      [](Scenario& s) -> double& { return s.piston.mass_ratio; }, 0.0, kInf, true));
  k.push_back(choice<ProtocolKind>("protocol.kind", "compaction protocol",
                                   [](Scenario& s) -> ProtocolKind& { return s.protocol.kind; },
                                   {{"shock", ProtocolKind::shock},
                                    {"strain", ProtocolKind::strain},
                                    {"vmin", ProtocolKind::vmin},
                                    {"quasistatic", ProtocolKind::quasistatic}}));
  k.push_back(real(
      "protocol.stress", "1", "piston stress sigma~ = sigma r / F_c (shock, vmin)",
      [](Scenario& s) -> double& { return s.protocol.stress; }, 0.0, kInf, true));
  k.push_back(real(
      "protocol.velocity", "length/time", "piston speed of strain control",
      [](Scenario& s) -> double& { return s.protocol.velocity; }, 0.0, kInf, true));
  k.push_back(real(
      "protocol.final_solid_fraction", "1", "strain control stops at this nu",
      [](Scenario& s) -> double& { return s.protocol.final_solid_fraction; }, 0.0, 1.0, true));
  k.push_back(real(
      "protocol.max_stress", "1", "strain control stops when sigma~_y exceeds it",
      [](Scenario& s) -> double& { return s.protocol.max_stress; }, 0.0, kInf, true));
  k.push_back(real(
      "protocol.stress_start", "1", "quasi-static: first sigma~ level",
      [](Scenario& s) -> double& { return s.protocol.stress_start; }, 0.0, kInf, true));
  k.push_back(real(
      "protocol.stress_end", "1", "quasi-static: last sigma~ level",
      [](Scenario& s) -> double& { return s.protocol.stress_end; }, 0.0, kInf, true));
  k.push_back(integer<int>(
      "protocol.levels", "1", "quasi-static: number of log-spaced levels",
      [](Scenario& s) -> int& { return s.protocol.levels; }, 1, 1000));
  k.push_back(real(
      "protocol.max_time", "time", "a run (a quasi-static level) stops at this time",
      [](Scenario& s) -> double& { return s.protocol.max_time; }, 0.0, kInf, true));
  k.push_back(real(
      "protocol.rest_energy", "F_c r", "at rest: kinetic energy per particle below",
      [](Scenario& s) -> double& { return s.protocol.rest_energy; }, 0.0, kInf, true));
  k.push_back(real(
      "protocol.rest_velocity", "length/time", "at rest: |piston velocity| below",
      [](Scenario& s) -> double& { return s.protocol.rest_velocity; }, 0.0, kInf, true));
  k.push_back(real(
      "protocol.rest_stress_tolerance", "1",
      "at rest: |piston stress - load| / max(load, F_c/r) below (shock, vmin, quasi-static)",
      [](Scenario& s) -> double& { return s.protocol.rest_stress_tolerance; }, 0.0, kInf, true));
  k.push_back(choice<RestRule>(
      "protocol.rest_rule",
      "at rest by window means over rest_time (settled) or every step of it (strict)",
      [](Scenario& s) -> RestRule& { return s.protocol.rest_rule; },
      {{"settled", RestRule::settled}, {"strict", RestRule::strict}}));
  k.push_back(boolean("protocol.rest_converged",
                      "at rest: every step of the window met the solver tolerance",
                      [](Scenario& s) -> bool& { return s.protocol.rest_converged; }));
  k.push_back(real("protocol.rest_time", "time",
                   "at rest: converged steps and every criterion above hold this long",
                   [](Scenario& s) -> double& { return s.protocol.rest_time; }));
  const auto dt = field_text(world_fields, "time_step");
  k.push_back(real(
      "solver.time_step", "time",
      "time step dt (within [1e-9, 10] sqrt(rho r^3 / F_c); default 2.5e-3 for dimension = 3)",
      [](Scenario& s) -> double& { return s.time_step; }, dt.lo, dt.hi, dt.lo_open));
  k.push_back(real(
      "solver.tolerance", "1", "NLGS stops when sum|dR|/sum|R| < tolerance (>= 1e-15)",
      [](Scenario& s) -> double& { return s.solver.tolerance; }, 1e-15, 1.0));
  k.push_back(integer<int>(
      "solver.max_sweeps", "1", "cap on sweeps per step",
      [](Scenario& s) -> int& { return s.solver.max_sweeps; }, 1, 1e8));
  k.push_back(real(
      "solver.alert_distance", "r",
      "lower bound of the per-pair alert distance, in particle radii (docs/physics.md, M3)",
      [](Scenario& s) -> double& { return s.solver_alert_distance; }, 0.0, 100.0));
  k.push_back(boolean("solver.warm_start", "start from the last step's impulses",
                      [](Scenario& s) -> bool& { return s.solver.warm_start; }));
  k.push_back(choice<SweepOrder>(
      "solver.order", "order of the contacts in a sweep",
      [](Scenario& s) -> SweepOrder& { return s.solver.order; }, options_of<SweepOrder>()));
  k.push_back(integer<std::uint64_t>(
      "solver.seed", "1", "seed of the sweep order (0: the scenario's seed)",
      [](Scenario& s) -> std::uint64_t& { return s.solver.seed; }, 0, 9.0e15));
  k.push_back(choice<SolverMethod>(
      "solver.method", "sequential (one thread) or strips (Gauss-Seidel in strips, parallel)",
      [](Scenario& s) -> SolverMethod& { return s.solver.method; }, options_of<SolverMethod>()));
  k.push_back(choice<SolverAcceleration>(
      "solver.acceleration",
      "acceleration of the sweeps: none, anderson, tresca, mprgp or newton (same solutions)",
      [](Scenario& s) -> SolverAcceleration& { return s.solver.acceleration; },
      options_of<SolverAcceleration>()));
  k.push_back(integer<int>(
      "solver.anderson_depth", "1", "sweeps mixed by Anderson acceleration",
      [](Scenario& s) -> int& { return s.solver.anderson_depth; }, 1, 64));
  k.push_back(integer<int>(
      "solver.threads", "1", "threads of the strips solver (same results for any count)",
      [](Scenario& s) -> int& { return s.solver.threads; }, 1, 1024));
  // Engine settings set as they are: meaning and range from settings_fields.hpp.
  const auto min_sweeps = field_text(solver_fields, "min_sweeps");
  k.push_back(integer<int>(
      "solver.min_sweeps", "1", min_sweeps.help,
      [](Scenario& s) -> int& { return s.solver.min_sweeps; }, min_sweeps.lo, min_sweeps.hi));
  const auto tresca = field_text(solver_fields, "tresca_sweeps");
  k.push_back(integer<int>(
      "solver.tresca_sweeps", "1", tresca.help,
      [](Scenario& s) -> int& { return s.solver.tresca_sweeps; }, tresca.lo, tresca.hi));
  const auto newton_interval = field_text(solver_fields, "newton_interval");
  k.push_back(integer<int>(
      "solver.newton_interval", "1", newton_interval.help,
      [](Scenario& s) -> int& { return s.solver.newton_interval; }, newton_interval.lo,
      newton_interval.hi));
  const auto newton_reg = field_text(solver_fields, "newton_regularisation");
  k.push_back(real(
      "solver.newton_regularisation", "1", newton_reg.help,
      [](Scenario& s) -> double& { return s.solver.newton_regularisation; }, newton_reg.lo,
      newton_reg.hi));
  const auto newton_damped = field_text(solver_fields, "newton_damped_regularisation");
  k.push_back(real(
      "solver.newton_damped_regularisation", "1", newton_damped.help,
      [](Scenario& s) -> double& { return s.solver.newton_damped_regularisation; },
      newton_damped.lo, newton_damped.hi));
  const auto law_tolerance = field_text(solver_fields, "law_tolerance");
  k.push_back(real(
      "solver.law_tolerance", "1", law_tolerance.help,
      [](Scenario& s) -> double& { return s.solver.law_tolerance; }, law_tolerance.lo,
      law_tolerance.hi));
  k.push_back(boolean("solver.law_residual", field_text(solver_fields, "law_residual").help,
                      [](Scenario& s) -> bool& { return s.solver.law_residual; }));
  const auto strip_rows = field_text(solver_fields, "strip_rows");
  k.push_back(integer<int>(
      "solver.strip_rows", "1", strip_rows.help,
      [](Scenario& s) -> int& { return s.solver.strip_rows; }, strip_rows.lo, strip_rows.hi));
  const auto per_thread = field_text(solver_fields, "rows_per_thread");
  k.push_back(integer<int>(
      "solver.rows_per_thread", "1", per_thread.help,
      [](Scenario& s) -> int& { return s.solver.rows_per_thread; }, per_thread.lo, per_thread.hi));
  k.push_back(choice<NeckFormation>(
      "neck_formation", field_text(world_fields, "neck_formation").help,
      [](Scenario& s) -> NeckFormation& { return s.neck_formation; }, options_of<NeckFormation>()));
  k.push_back(real("gravity", "length/time^2", "gravity along -y (0: none)",
                   [](Scenario& s) -> double& { return s.gravity; }));
  k.push_back(real(
      "output.series_interval", "time", "time between rows of series.csv",
      [](Scenario& s) -> double& { return s.output.series_interval; }, 0.0, kInf, true));
  k.push_back(real("output.profile_interval", "time", "time between profiles (0: none)",
                   [](Scenario& s) -> double& { return s.output.profile_interval; }));
  k.push_back(integer<int>(
      "output.profile_bins", "1", "bins of the profiles along y",
      [](Scenario& s) -> int& { return s.output.profile_bins; }, 1, 100000));
  k.push_back(real("output.vtk_interval", "time",
                   "time between ParaView frames (0: initial and final only)",
                   [](Scenario& s) -> double& { return s.output.vtk_interval; }));
  k.push_back(boolean("output.png", "pictures of the initial and final states",
                      [](Scenario& s) -> bool& { return s.output.png; }));
  k.push_back(real("output.png_interval", "time",
                   "time between pictures/frame_NNNNNN.png during the run (0: none)",
                   [](Scenario& s) -> double& { return s.output.png_interval; }));
  k.push_back(integer<int>(
      "output.checkpoint_steps", "1", "steps between checkpoints (0: none)",
      [](Scenario& s) -> int& { return s.output.checkpoint_steps; }, 0, 1e9));
  k.push_back(boolean("output.progress", "progress bar on a terminal",
                      [](Scenario& s) -> bool& { return s.output.progress; }));
  k.push_back(real(
      "analysis.nu_max", "1", "nu_max of the V_min run for the volume excess (0: unknown)",
      [](Scenario& s) -> double& { return s.analysis.nu_max; }, 0.0, 1.0));
  return k;
}

}  // namespace

const std::vector<ScenarioKey>& scenario_keys() {
  static const std::vector<ScenarioKey> keys = make_keys();
  return keys;
}

std::string describe_scenario_keys() {
  const Scenario defaults;
  std::string out;
  for (const auto& k : scenario_keys()) {
    out += "  " + k.path + " = " + k.write(defaults) + "\n      " + k.help + " [" + k.type +
           (k.unit == "-" ? "" : ", " + k.unit) + "]\n";
  }
  return out;
}

}  // namespace compacta
