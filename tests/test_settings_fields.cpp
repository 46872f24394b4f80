// The engine's settings are listed once (src/settings_fields.hpp): every field of Material,
// SolverSettings and WorldSettings is in the list, every scenario key the list names exists, a
// field without a key says why, every key that sets its field as it is reaches the engine
// (World settings of the scenario), every key's default is the list's scenario default (the
// engine's unless the list says otherwise and why), and the analysis package's copy of the
// defaults is `compacta settings --json`. A field added to a struct without a list entry, a key
// renamed, or a default written into run/scenario.hpp that the list does not hold, fails here.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>
#include <nlohmann/json.hpp>

#include <concepts>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <tuple>
#include <type_traits>

#include "constants.hpp"
#include "packing_setup.hpp"
#include "scenario_io.hpp"
#include "scenario_keys.hpp"
#include "settings_fields.hpp"
#include "settings_listing.hpp"

namespace compacta {
namespace {

// Converts to anything: counts the initialisers an aggregate takes, i.e. its fields.
struct AnyField {
  template <class T>
  constexpr operator T() const {
    return T{};
  }
};

template <class T, class... A>
constexpr std::size_t field_count() {
  if constexpr (requires { T{A{}..., AnyField{}}; }) {
    return field_count<T, A..., AnyField>();
  } else {
    return sizeof...(A);
  }
}

TEST(SettingsFields, EveryFieldOfTheEngineSettingsStructsIsListed) {
  static_assert(std::is_aggregate_v<Material> && std::is_aggregate_v<SolverSettings> &&
                std::is_aggregate_v<WorldSettings>);
  EXPECT_EQ(field_count<Material>(), std::tuple_size_v<decltype(material_fields)>);
  EXPECT_EQ(field_count<SolverSettings>(), std::tuple_size_v<decltype(solver_fields)>);
  EXPECT_EQ(field_count<WorldSettings>(), std::tuple_size_v<decltype(world_fields)>);
}

bool key_exists(const std::string& key) {
  for (const ScenarioKey& k : scenario_keys()) {
    // A field holding a struct names the table of its keys.
    if (k.path == key || k.path.rfind(key + ".", 0) == 0) return true;
  }
  return false;
}

template <class Tuple>
void expect_keys(const Tuple& fields, const std::string& prefix) {
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              SCOPED_TRACE(f.name);
              if (*f.key) {
                EXPECT_TRUE(key_exists(prefix + f.key)) << prefix + f.key;
              } else {
                EXPECT_STRNE(f.note, "") << "a field without a scenario key says why";
              }
              EXPECT_STRNE(f.help, "");
              EXPECT_STRNE(f.unit, "");
            }(),
            ...);
      },
      fields);
}

TEST(SettingsFields, EveryListedScenarioKeyExistsAndEveryFieldWithoutOneSaysWhy) {
  for (const char* table : {"particles.", "floor.", "piston_wall."})
    expect_keys(material_fields, table);
  expect_keys(solver_fields, "");
  expect_keys(world_fields, "");
}

// A value other than `base`, within [lo, hi], as TOML text.
template <class T>
std::string other_value(const T& base, double lo, double hi, T& value) {
  std::ostringstream o;
  o.precision(17);
  if constexpr (std::is_same_v<T, bool>) {
    value = !base;
    o << (value ? "true" : "false");
  } else if constexpr (std::is_enum_v<T>) {
    const std::size_t n = std::size(EnumNames<T>::names);
    value = static_cast<T>((static_cast<std::size_t>(base) + 1) % n);
    o << '"' << enum_name(value) << '"';
  } else if constexpr (std::is_floating_point_v<T>) {
    value = base + 0.25 <= hi ? base + 0.25 : 0.5 * (base + lo);
    o << value;
  } else if constexpr (std::is_integral_v<T>) {
    value = static_cast<double>(base) + 1 <= hi ? base + 1 : static_cast<T>(lo);
    o << value;
  }
  return o.str();
}

// The TOML text that sets `key` ("table.name" or "name").
std::string toml_setting(const std::string& key, const std::string& value) {
  const auto dot = key.find('.');
  if (dot == std::string::npos) return key + " = " + value + "\n";
  return "[" + key.substr(0, dot) + "]\n" + key.substr(dot + 1) + " = " + value + "\n";
}

// For every field whose key sets it as it is (no note): a scenario that sets another value
// gives the engine that value, and nothing else of the field's struct changes.
template <class S, class Tuple, class Get>
void expect_keys_reach_the_engine(const Tuple& fields, const std::string& prefix, Get get) {
  const WorldSettings base = world_settings(Scenario{}, 10.0);
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              using T = std::remove_cvref_t<decltype(get(base).*(f.member))>;
              if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
                if (!*f.key || *f.note) return;
                SCOPED_TRACE(prefix + f.key);
                T value{};
                const std::string text = toml_setting(
                    prefix + f.key, other_value(get(base).*(f.member), f.lo, f.hi, value));
                const WorldSettings ws = world_settings(parse_scenario(text, "key.toml"), 10.0);
                EXPECT_EQ(get(ws).*(f.member), value) << text;
                EXPECT_NE(get(base).*(f.member), value);
              }
            }(),
            ...);
      },
      fields);
}

TEST(SettingsFields, EveryKeyThatSetsAFieldAsItIsReachesTheEngine) {
  expect_keys_reach_the_engine<Material>(
      material_fields, "particles.",
      [](const WorldSettings& ws) -> const Material& { return ws.particle_material; });
  expect_keys_reach_the_engine<SolverSettings>(
      solver_fields, "",
      [](const WorldSettings& ws) -> const SolverSettings& { return ws.solver; });
  expect_keys_reach_the_engine<WorldSettings>(
      world_fields, "", [](const WorldSettings& ws) -> const WorldSettings& { return ws; });
}

const ScenarioKey* find_key(const std::string& path) {
  for (const ScenarioKey& k : scenario_keys()) {
    if (k.path == path) return &k;
  }
  return nullptr;
}

// The key's default as its TOML text reads (what --help, the resolved scenario.toml and
// `compacta settings --json` show) equals `expected`.
template <class T>
void expect_key_default(const Scenario& s, const std::string& path, const T& expected) {
  SCOPED_TRACE(path);
  const ScenarioKey* k = find_key(path);
  ASSERT_NE(k, nullptr);
  const std::string text = k->write(s);
  const toml::table t = toml::parse("v = " + text);
  if constexpr (std::is_same_v<T, bool>) {
    EXPECT_EQ(t["v"].value_exact<bool>(), std::optional<bool>(expected)) << text;
  } else if constexpr (std::is_enum_v<T>) {
    EXPECT_EQ(t["v"].value_exact<std::string>(), std::optional<std::string>(enum_name(expected)))
        << text;
  } else if constexpr (std::is_floating_point_v<T>) {
    EXPECT_EQ(t["v"].value<double>(), std::optional<double>(expected)) << text;
  } else {
    EXPECT_EQ(t["v"].value<std::int64_t>(), std::optional<std::int64_t>(expected)) << text;
  }
}

// For every number, boolean or choice with a scenario key: the key's default is the list's
// scenario default (particles.*), or the engine's (floor.*, piston_wall.*: walls keep the
// engine's Material). A default listed for the scenario differs from the engine's and says why.
template <class Tuple>
void expect_defaults(const Scenario& s, const Tuple& fields, bool material) {
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              SCOPED_TRACE(f.name);
              using T = std::remove_cvref_t<decltype(engine_default(f))>;
              if (f.scenario) {
                if constexpr (std::equality_comparable<T>) {
                  EXPECT_FALSE(*f.scenario == engine_default(f))
                      << "a scenario default equal to the engine's is a restatement";
                }
                EXPECT_STRNE(f.why, "") << "a scenario default other than the engine's says why";
              } else {
                EXPECT_STREQ(f.why, "");
              }
              if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
                if (!*f.key) return;
                if (material) {
                  expect_key_default(s, std::string("particles.") + f.key, scenario_default(f));
                  expect_key_default(s, std::string("floor.") + f.key, engine_default(f));
                  expect_key_default(s, std::string("piston_wall.") + f.key, engine_default(f));
                } else {
                  expect_key_default(s, f.key, scenario_default(f));
                }
              }
            }(),
            ...);
      },
      fields);
}

// For every number with a scenario key: the key accepts the list's range and refuses what lies
// outside it, the lower bound itself where the list marks it open (lo_open): the range is
// defined once, in the list, for the keys as for the Python properties.
template <class Tuple>
void expect_ranges(const Tuple& fields, bool material) {
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              using T = std::remove_cvref_t<decltype(engine_default(f))>;
              if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
                if (!*f.key || (f.lo == 0.0 && f.hi == 0.0)) return;
                const std::string path = material ? std::string("particles.") + f.key : f.key;
                SCOPED_TRACE(path);
                const ScenarioKey* k = find_key(path);
                ASSERT_NE(k, nullptr);
                const auto accepts = [&](double x) {
                  Scenario sc;
                  if constexpr (std::is_floating_point_v<T>) {
                    return k->read(sc, toml::value<double>(x)).empty();
                  } else {
                    return k->read(sc, toml::value<std::int64_t>(static_cast<std::int64_t>(x)))
                        .empty();
                  }
                };
                const double step = std::is_floating_point_v<T> ? 1e-6 : 1.0;
                // The one exception: a scenario's box is always periodic, so box.period_x
                // refuses L_x = 0, which for a bare World means "no period" (its default).
                const bool periodic_box = path == "box.period_x";
                if (std::isfinite(f.lo)) {
                  EXPECT_EQ(accepts(f.lo), !f.lo_open && !periodic_box) << "lower bound " << f.lo;
                  EXPECT_FALSE(accepts(f.lo - step * std::max(1.0, std::abs(f.lo))));
                }
                if (std::isfinite(f.hi) && f.hi < 9e15) {
                  EXPECT_TRUE(accepts(f.hi)) << "upper bound " << f.hi;
                  EXPECT_FALSE(accepts(f.hi + step * std::max(1.0, std::abs(f.hi))));
                }
              }
            }(),
            ...);
      },
      fields);
}

TEST(SettingsFields, EveryNumericKeyAcceptsExactlyTheListsRange) {
  expect_ranges(material_fields, true);
  expect_ranges(solver_fields, false);
  expect_ranges(world_fields, false);
}

TEST(SettingsFields, EveryKeysDefaultIsTheListsScenarioDefault) {
  expect_defaults(Scenario{}, material_fields, true);
  expect_defaults(Scenario{}, solver_fields, false);
  expect_defaults(Scenario{}, world_fields, false);
  // The Scenario's structs are the list's (run/scenario.hpp takes them from it).
  const Scenario s;
  EXPECT_EQ(s.solver.tolerance, *std::get<0>(solver_fields).scenario);
  EXPECT_EQ(s.particles.friction, *std::get<0>(material_fields).scenario);
  EXPECT_EQ(s.floor.friction, Material{}.friction);
}

// The check above fails for a scenario default that is not the list's (here: particles.friction
// and solver.max_sweeps as a second definition in run/scenario.hpp would set them).
TEST(SettingsFields, ADefaultThatDisagreesWithTheListFails) {
  Scenario s;
  s.particles.friction = 0.5;
  EXPECT_NONFATAL_FAILURE(expect_defaults(s, material_fields, true), "0.5");
  s = Scenario{};
  s.solver.max_sweeps = 2000;
  EXPECT_NONFATAL_FAILURE(expect_defaults(s, solver_fields, false), "2000");
}

// analysis/compacta_analysis/compacta_defaults.json is `compacta settings --json` (regenerate:
// build/release/apps/compacta settings --json > analysis/compacta_analysis/compacta_defaults.json).
TEST(SettingsFields, AnalysisDefaultsAreTheSettingsJson) {
  const std::string json = settings_json();
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(j["constants"]["ballistic_solid_fraction"].get<double>(), kBallisticSolidFraction);
  EXPECT_EQ(j["scenario"]["particles.friction"].get<double>(), Scenario{}.particles.friction);
  EXPECT_EQ(j["scenario"]["solver.order"].get<std::string>(), "random_each_sweep");
  EXPECT_EQ(j["scenario"].size(), scenario_keys().size());
  std::ifstream in(std::string(COMPACTA_SOURCE_DIR) +
                   "/analysis/compacta_analysis/compacta_defaults.json");
  ASSERT_TRUE(in) << "analysis/compacta_analysis/compacta_defaults.json";
  const std::string file{std::istreambuf_iterator<char>(in), {}};
  EXPECT_EQ(file, json);
}

TEST(SettingsFields, EnumNamesAreTheScenarioKeysChoices) {
  // The scenario's choices of an engine enum are its names, in the order of its values.
  for (const ScenarioKey& k : scenario_keys()) {
    if (k.path == "solver.acceleration") {
      EXPECT_EQ(k.type, "one of none|anderson|tresca|mprgp|newton");
    }
    if (k.path == "solver.order") {
      EXPECT_EQ(k.type, "one of random_each_sweep|random_each_step|fixed|symmetric_y");
    }
  }
  EXPECT_STREQ(enum_name(SolverAcceleration::tresca), "tresca");
  EXPECT_STREQ(enum_name(SolverAcceleration::mprgp), "mprgp");
  EXPECT_STREQ(enum_name(SolverAcceleration::newton), "newton");
  EXPECT_STREQ(enum_name(NeckFormation::within_range), "within_range");
  EXPECT_STREQ(enum_name(RollingLaw::neck), "neck");
}

// docs/settings.md holds the output of `compacta settings` between its ```text fences:
// regenerate it (docs/settings.md says how) when the list changes.
TEST(SettingsFields, DocsSettingsMdIsTheSettingsListing) {
  std::ifstream in(std::string(COMPACTA_SOURCE_DIR) + "/docs/settings.md");
  ASSERT_TRUE(in) << "docs/settings.md";
  const std::string doc{std::istreambuf_iterator<char>(in), {}};
  const std::string open = "```text\n";
  const auto begin = doc.find(open);
  ASSERT_NE(begin, std::string::npos);
  const auto end = doc.find("```", begin + open.size());
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(doc.substr(begin + open.size(), end - begin - open.size()), describe_engine_settings());
}

}  // namespace
}  // namespace compacta
