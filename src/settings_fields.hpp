// The one list of the engine's settings fields (settings.hpp): for every field of Material,
// SolverSettings and WorldSettings its name, unit, meaning, range, the scenario key that sets it
// (or why none does) and, where a scenario's default differs from the engine's, that default
// and why. The engine's defaults are the structs' own (read from a default-constructed struct,
// never restated); the scenario's defaults of these fields (run/scenario.hpp) are taken from
// here. The Python module's properties and docstrings are generated from it (python/), the
// settings listing (`compacta settings`, `compacta settings --json`) prints it, and
// tests/test_settings_fields.cpp fails when a struct field is missing here, names a scenario key
// that does not exist, or a scenario key's default is not the one listed here.
#pragma once

#include <cstddef>
#include <iterator>
#include <limits>
#include <optional>
#include <tuple>
#include <type_traits>

#include "settings.hpp"

namespace compacta {

// One field of settings struct S of type T. lo/hi: the accepted range (numbers; ±inf none).
// key: the scenario key that sets the field, "" where the scenario sets it otherwise; note:
// how the scenario sets it then, or why it has no key. scenario: the scenario's default where
// it is not the engine's (for a Material: of particles.*; floor.* and piston_wall.* keep the
// engine's), with why: the engine's default serves a bare World (tests, Python scenes), the
// scenario's the compaction runs.
template <class S, class T>
struct SettingsField {
  const char* name;
  T S::*member;
  const char* unit;  // "1" dimensionless, "-" not a number
  const char* help;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  const char* key = "";
  const char* note = "";
  std::optional<T> scenario = std::nullopt;
  const char* why = "";
  bool lo_open = false;  // the range is (lo, hi]: lo itself is refused
};

// The engine's default of a field: the value in a default-constructed struct.
template <class S, class T>
constexpr T engine_default(const SettingsField<S, T>& f) {
  return S{}.*(f.member);
}

// The scenario's default of a field: its `scenario` value, else the engine's.
template <class S, class T>
constexpr T scenario_default(const SettingsField<S, T>& f) {
  return f.scenario ? *f.scenario : engine_default(f);
}

// A struct S with the scenario's default in every field of `fields` (the list of S).
template <class S, class Tuple>
constexpr S with_scenario_defaults(const Tuple& fields) {
  S s{};
  std::apply([&](const auto&... f) { ((s.*(f.member) = scenario_default(f)), ...); }, fields);
  return s;
}

// The scenario's default of the field `member` of S in `fields` (the list of S).
template <class S, class T, class Tuple>
constexpr T scenario_default_of(const Tuple& fields, T S::*member) {
  T v = S{}.*member;
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              if constexpr (std::is_same_v<decltype(f.member), T S::*>) {
                if (f.member == member) v = scenario_default(f);
              }
            }(),
            ...);
      },
      fields);
  return v;
}

namespace settings_detail {
inline constexpr double kInf = std::numeric_limits<double>::infinity();
}

// The names of the settings' enums, in the order of their values: the scenario keys' choices,
// the settings listing and the Python enums use them.
inline constexpr const char* kRollingLawNames[] = {"load", "neck"};
inline constexpr const char* kNeckFormationNames[] = {"on_contact", "within_range"};
inline constexpr const char* kSweepOrderNames[] = {"random_each_sweep", "random_each_step", "fixed",
                                                   "symmetric_y"};
inline constexpr const char* kSolverMethodNames[] = {"sequential", "strips"};
inline constexpr const char* kSolverAccelerationNames[] = {"none", "anderson", "tresca", "mprgp",
                                                           "newton"};

template <class E>
struct EnumNames;
template <>
struct EnumNames<RollingLaw> {
  static constexpr auto& names = kRollingLawNames;
};
template <>
struct EnumNames<NeckFormation> {
  static constexpr auto& names = kNeckFormationNames;
};
template <>
struct EnumNames<SweepOrder> {
  static constexpr auto& names = kSweepOrderNames;
};
template <>
struct EnumNames<SolverMethod> {
  static constexpr auto& names = kSolverMethodNames;
};
template <>
struct EnumNames<SolverAcceleration> {
  static constexpr auto& names = kSolverAccelerationNames;
};

// The name of an enum value ("?" for a value outside the list).
template <class E>
const char* enum_name(E e) {
  const auto i = static_cast<std::size_t>(e);
  return i < std::size(EnumNames<E>::names) ? EnumNames<E>::names[i] : "?";
}

// The keys of a scenario Material are under particles., floor. or piston_wall.; `key` holds
// the part after the prefix.
inline constexpr auto material_fields = std::make_tuple(
    SettingsField<Material, double>{
        "friction", &Material::friction, "1",
        "Coulomb friction coefficient mu: |R_t| <= mu (R_n + F_c)", 0.0, 1e4, "friction", "", 0.3,
        "the studies' powder (docs/studies.md); a bare World is frictionless"},
    SettingsField<Material, double>{
        "rolling_friction", &Material::rolling_friction, "1",
        "rolling friction coefficient mu_r: |T_r| <= mu_r rbar (R_n + F_c) (law load)", 0.0, 1e4,
        "rolling_friction", "", 1.0, "chosen by the rolling study (issue 10, docs/studies.md)"},
    SettingsField<Material, double>{
        "torsion_friction", &Material::torsion_friction, "1",
        "torsion friction coefficient mu_o: |T_o| <= mu_o rbar (R_n + F_c) (3D only; ignored in "
        "2D)",
        0.0, 1e4, "torsion_friction"},
    SettingsField<Material, double>{
        "cohesion_force", &Material::cohesion_force, "force",
        "tensile strength F_c of a neck (0: no cohesion); the force unit of sigma~", 0.0,
        settings_detail::kInf, "cohesion_force", "", 1.0,
        "cohesive powder, the force unit F_c = 1; a bare World has no cohesion"},
    SettingsField<Material, double>{"cohesion_range", &Material::cohesion_range, "length",
                                    "gap d_c at which a neck breaks", 0.0, settings_detail::kInf,
                                    "cohesion_range", "", std::nullopt, "", true},
    SettingsField<Material, RollingLaw>{
        "rolling_law", &Material::rolling_law, "-",
        "normal force of the rolling threshold: load (R_n + F_c) or neck (min(R_n + F_c, F_c) "
        "on necked contacts only)",
        0, 0, "rolling_law", "", RollingLaw::neck,
        "chosen by the rolling study (issue 10, docs/studies.md)"});

inline constexpr auto solver_fields = std::make_tuple(
    SettingsField<SolverSettings, double>{
        "tolerance", &SolverSettings::tolerance, "1",
        "epsilon: a step's sweeps stop when sum|dR| / sum|R| over a sweep is below it", 1e-15, 1.0,
        "solver.tolerance", "", 1e-3,
        "gives the ensemble-mean nu of 1e-5 within its error (docs/performance.md, \"Converged "
        "defaults\")"},
    SettingsField<SolverSettings, double>{
        "law_tolerance", &SolverSettings::law_tolerance, "1",
        "a step that meets epsilon also needs its contact-law residual (M11b, mean over rows, "
        "relative to the mean force) at or below it; tested after each sweep that meets "
        "epsilon, one extra pass each (0: not tested)",
        0.0, 1.0, "solver.law_tolerance"},
    SettingsField<SolverSettings, int>{
        "max_sweeps", &SolverSettings::max_sweeps, "1",
        "cap on the sweeps of one step; a step that reaches it is counted", 1, 1e8,
        "solver.max_sweeps", "", 1000, "with the scenario's tolerance (docs/performance.md)"},
    SettingsField<SolverSettings, int>{"min_sweeps", &SolverSettings::min_sweeps, "1",
                                       "sweeps done before the stopping rule is tested", 1, 1e8,
                                       "solver.min_sweeps"},
    SettingsField<SolverSettings, bool>{"warm_start", &SolverSettings::warm_start, "-",
                                        "start each step from the last step's impulses of the "
                                        "pairs that persist",
                                        0, 0, "solver.warm_start"},
    SettingsField<SolverSettings, SweepOrder>{"order", &SolverSettings::order, "-",
                                              "order in which a sweep visits the contacts", 0, 0,
                                              "solver.order"},
    SettingsField<SolverSettings, std::uint64_t>{
        "seed", &SolverSettings::seed, "1",
        "seed of the sweep order, apart from the packing's (scenario: 0 takes the scenario "
        "seed)",
        0, 9.0e15, "solver.seed", "", 0, "0: the scenario's seed seeds the sweeps too"},
    SettingsField<SolverSettings, SolverMethod>{
        "method", &SolverSettings::method, "-",
        "sequential (one thread) or strips (Gauss-Seidel in strips, parallel)", 0, 0,
        "solver.method"},
    SettingsField<SolverSettings, SolverAcceleration>{
        "acceleration", &SolverSettings::acceleration, "-",
        "acceleration of the sweeps: none, anderson, tresca, mprgp or newton (the same "
        "solutions)",
        0, 0, "solver.acceleration", "", SolverAcceleration::newton,
        "fastest converged (docs/performance.md); 3D runs get none"},
    SettingsField<SolverSettings, int>{"anderson_depth", &SolverSettings::anderson_depth, "1",
                                       "sweeps mixed by Anderson acceleration", 1, 64,
                                       "solver.anderson_depth"},
    SettingsField<SolverSettings, int>{
        "tresca_sweeps", &SolverSettings::tresca_sweeps, "1",
        "tresca, mprgp: cap on the sweeps (products) of one frozen-threshold problem", 1, 1e8,
        "solver.tresca_sweeps"},
    SettingsField<SolverSettings, int>{
        "newton_interval", &SolverSettings::newton_interval, "1",
        "newton: plain sweeps between two Newton corrections of the normal impulses", 1, 1e8,
        "solver.newton_interval"},
    SettingsField<SolverSettings, double>{
        "newton_regularisation", &SolverSettings::newton_regularisation, "1",
        "newton: relative diagonal added to the normal Delassus matrix before its factorization",
        0.0, 1.0, "solver.newton_regularisation"},
    SettingsField<SolverSettings, double>{
        "newton_damped_regularisation", &SolverSettings::newton_damped_regularisation, "1",
        "newton: relative diagonal of the damped factorization, tried when a Newton step "
        "raises the energy (0: none)",
        0.0, 1.0, "solver.newton_damped_regularisation"},
    SettingsField<SolverSettings, bool>{
        "law_residual", &SolverSettings::law_residual, "-",
        "compute the contact-law residual at the end of every solve (one extra pass)", 0, 0,
        "solver.law_residual"},
    SettingsField<SolverSettings, int>{
        "threads", &SolverSettings::threads, "1",
        "threads of the strips sweep (the same bits for every count)", 1, 1024, "solver.threads"},
    SettingsField<SolverSettings, int>{
        "strip_rows", &SolverSettings::strip_rows, "1",
        "strips: rows at least in each strip of the parallel sweep (the visiting order)", 1, 1e9,
        "solver.strip_rows"},
    SettingsField<SolverSettings, int>{
        "rows_per_thread", &SolverSettings::rows_per_thread, "1",
        "strips: contact rows at least per thread (fewer threads on small problems)", 1, 1e9,
        "solver.rows_per_thread"});

inline constexpr auto world_fields = std::make_tuple(
    SettingsField<WorldSettings, double>{
        "time_step", &WorldSettings::time_step, "time", "time step dt of implicit Euler", 0.0, 1e3,
        "solver.time_step", "", 1e-2,
        "with the scenario's tolerance, the nu of dt = 5e-3 (docs/performance.md)", true},
    SettingsField<WorldSettings, Vec2>{
        "gravity", &WorldSettings::gravity, "length/time^2",
        "gravitational acceleration g, any direction (none by default)", 0, 0, "gravity",
        "the scenario key is g along -y"},
    SettingsField<WorldSettings, bool>{
        "periodic_x", &WorldSettings::periodic_x, "-",
        "periodic boundary in x: positions wrapped into [0, period_x), minimum image", 0, 0, "",
        "scenarios are always periodic in x"},
    SettingsField<WorldSettings, double>{
        "period_x", &WorldSettings::period_x, "length",
        "period L_x; must exceed twice the largest pair reach", 0.0, settings_detail::kInf,
        "box.period_x", "or from box.aspect_ratio", 40.0,
        "a scenario's box is periodic; a bare World is not (0: no period)"},
    SettingsField<WorldSettings, Material>{
        "particle_material", &WorldSettings::particle_material, "-",
        "particle-particle contact law (walls carry their own)", 0, 0, "particles"},
    SettingsField<WorldSettings, NeckFormation>{
        "neck_formation", &WorldSettings::neck_formation, "-",
        "when a pair acquires its neck: on_contact (when it touches) or within_range (gap < "
        "d_c)",
        0, 0, "neck_formation"},
    SettingsField<WorldSettings, double>{
        "alert_distance", &WorldSettings::alert_distance, "length",
        "lower bound of the per-pair alert distance (docs/physics.md, M3)", 0.0,
        settings_detail::kInf, "solver.alert_distance", "the scenario key is in particle radii"},
    SettingsField<WorldSettings, SolverSettings>{"solver", &WorldSettings::solver, "-",
                                                 "the contact solver (SolverSettings)", 0, 0,
                                                 "solver"});

}  // namespace compacta
