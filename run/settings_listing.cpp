#include "settings_listing.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>
#include <type_traits>

#include "constants.hpp"
#include "scenario.hpp"
#include "scenario_keys.hpp"
#include "settings_fields.hpp"

namespace compacta {

namespace {

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

template <class T>
std::string text_of(const T& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else if constexpr (std::is_enum_v<T>) {
    return std::string("\"") + enum_name(v) + "\"";
  } else if constexpr (std::is_floating_point_v<T>) {
    return number(v);
  } else if constexpr (std::is_integral_v<T>) {
    return std::to_string(v);
  } else if constexpr (std::is_same_v<T, Vec2>) {
    return "(" + number(v.x) + ", " + number(v.y) + ")";
  } else {
    return "(see its fields)";
  }
}

template <class T>
const char* type_of() {
  if constexpr (std::is_same_v<T, bool>) {
    return "boolean";
  } else if constexpr (std::is_enum_v<T>) {
    return "choice";
  } else if constexpr (std::is_floating_point_v<T>) {
    return "float";
  } else if constexpr (std::is_integral_v<T>) {
    return "integer";
  } else if constexpr (std::is_same_v<T, Vec2>) {
    return "vector";
  } else {
    return "struct";
  }
}

std::string key_default(const std::string& key) {
  static const Scenario defaults;
  for (const ScenarioKey& k : scenario_keys()) {
    if (k.path == key) return key + " = " + k.write(defaults);
  }
  return key + ".*";
}

template <class S, class Tuple>
void describe(std::string& out, const char* owner, const Tuple& fields, bool material) {
  const S defaults{};
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              using T = std::remove_cvref_t<decltype(defaults.*(f.member))>;
              out += std::string("  ") + owner + "." + f.name + " = " +
                     text_of(defaults.*(f.member)) + "  [" + type_of<T>() +
                     (std::string(f.unit) == "-" ? "" : std::string(", ") + f.unit);
              if (!(f.lo == 0.0 && f.hi == 0.0)) {
                out += std::string(", range ") + (f.lo_open ? "(" : "[") + number(f.lo) + ", " +
                       number(f.hi) + "]";
              }
              out += "]\n      " + std::string(f.help) + "\n      scenario: ";
              if (!*f.key) {
                out += std::string(f.note) + "\n";
              } else if (material) {
                out += key_default(std::string("particles.") + f.key) + ", " +
                       key_default(std::string("floor.") + f.key) + ", " +
                       key_default(std::string("piston_wall.") + f.key) + "\n";
              } else if constexpr (std::is_class_v<T> && !std::is_same_v<T, Vec2>) {
                out += std::string("the keys ") + f.key + ".*\n";
              } else {
                out +=
                    key_default(f.key) + (*f.note ? std::string(" (") + f.note + ")" : "") + "\n";
              }
              if (f.scenario) out += "      not the engine's default: " + std::string(f.why) + "\n";
            }(),
            ...);
      },
      fields);
}

// A number as JSON, the shortest text that reads back to the same double.
std::string json_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string settings_json() {
  std::string out =
      "{\n  \"about\": \"compacta settings --json: the defaults of the scenario keys and the "
      "constants of the runs (docs/settings.md)\",\n  \"constants\": {";
  const char* sep = "\n";
  for (const NamedConstant& c : kConstants) {
    out += sep + std::string("    \"") + c.name + "\": " + json_number(c.value);
    sep = ",\n";
  }
  out += "\n  },\n  \"scenario\": {";
  // A key's TOML value is JSON too: numbers, true/false, strings with \" and \\ escaped.
  const Scenario defaults;
  sep = "\n";
  for (const ScenarioKey& k : scenario_keys()) {
    out += sep + std::string("    \"") + k.path + "\": " + k.write(defaults);
    sep = ",\n";
  }
  return out + "\n  }\n}\n";
}

std::string describe_engine_settings() {
  std::string out =
      "Engine settings (src/settings.hpp; Python compacta.WorldSettings, SolverSettings,\n"
      "Material): the engine's default, then the scenario key with the scenario's default.\n";
  describe<WorldSettings>(out, "WorldSettings", world_fields, false);
  describe<SolverSettings>(out, "SolverSettings", solver_fields, false);
  describe<Material>(out, "Material", material_fields, true);
  return out;
}

}  // namespace compacta
