// compacta._core, the engine's settings: the enums, Material, SolverSettings and WorldSettings
// with a property per field of src/settings_fields.hpp (docstring: meaning, unit, the engine's
// and a scenario's default, range, scenario key), engine_settings(), and the constants of
// run/constants.hpp.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <deque>
#include <iterator>
#include <sstream>
#include <string>
#include <type_traits>

#include "bindings.hpp"
#include "constants.hpp"
#include "packing_setup.hpp"
#include "settings_fields.hpp"
#include "settings_listing.hpp"

namespace compacta::python {
namespace {

// Docstrings live as long as the module.
const char* keep(std::string s) {
  static std::deque<std::string> store;
  store.push_back(std::move(s));
  return store.back().c_str();
}

std::string range_text(double lo, double hi, bool lo_open = false) {
  if (lo == -settings_detail::kInf && hi == settings_detail::kInf) return "";
  if (lo == 0.0 && hi == 0.0) return "";  // not a number
  std::ostringstream o;
  o << ", range " << (lo_open ? "(" : "[") << lo << ", ";
  if (hi == settings_detail::kInf) {
    o << "inf";
  } else {
    o << hi;
  }
  o << "]";
  return o.str();
}

// Binds every field of a settings tuple as a read/write property documented with its unit,
// default, range and scenario key.
template <class S, class Tuple>
void bind_fields(py::class_<S>& cls, const Tuple& fields, const std::string& key_prefix) {
  const S defaults{};
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              const std::string def = py::repr(py::cast(defaults.*(f.member)));
              std::string doc = std::string(f.help) + " [" + f.unit + "], default " + def +
                                range_text(f.lo, f.hi, f.lo_open) + ".";
              using T = std::remove_cvref_t<decltype(defaults.*(f.member))>;
              if (f.scenario) {
                doc += " A scenario's default is " + std::string(py::repr(py::cast(*f.scenario))) +
                       " (" + f.why + ").";
              }
              if (*f.key && std::is_class_v<T> && !std::is_same_v<T, Vec2>) {
                doc += std::string(" Scenario keys: ") + f.key + ".*.";
              } else if (*f.key) {
                doc += " Scenario key: " + key_prefix + f.key;
                doc += *f.note ? std::string(" (") + f.note + ")." : std::string(".");
              } else if (*f.note) {
                doc += std::string(" Scenario: ") + f.note + ".";
              }
              if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
                // Numbers outside the field's range are refused, as the scenario keys do.
                const auto member = f.member;
                const double lo = f.lo, hi = f.hi;
                const bool lo_open = f.lo_open;
                const std::string name = f.name;
                cls.def_property(
                    f.name, [member](const S& s) { return s.*member; },
                    [member, lo, hi, lo_open, name](S& s, T v) {
                      const auto x = static_cast<double>(v);
                      if (!(lo == 0.0 && hi == 0.0) &&
                          (!(x >= lo && x <= hi) || (lo_open && x == lo))) {
                        const std::string range = range_text(lo, hi, lo_open);
                        throw py::value_error(name + " = " + std::string(py::repr(py::cast(v))) +
                                              " out of the" +
                                              range.substr(std::min<std::size_t>(1, range.size())));
                      }
                      s.*member = v;
                    },
                    keep(doc));
              } else {
                cls.def_readwrite(f.name, f.member, keep(doc));
              }
            }(),
            ...);
      },
      fields);
}

template <class S, class Tuple>
void append_rows(py::list& rows, const char* owner, const Tuple& fields) {
  const S defaults{};
  std::apply(
      [&](const auto&... f) {
        (
            [&] {
              py::dict d;
              d["struct"] = owner;
              d["name"] = f.name;
              d["unit"] = f.unit;
              d["default"] = py::cast(defaults.*(f.member));
              d["type"] = py::type::of(d["default"]).attr("__name__");
              d["range"] = (f.lo == 0.0 && f.hi == 0.0) ? py::object(py::none())
                                                        : py::object(py::make_tuple(f.lo, f.hi));
              d["range_open_below"] = f.lo_open;
              d["help"] = f.help;
              d["key"] = f.key;
              d["note"] = f.note;
              d["scenario_default"] = py::cast(scenario_default(f));
              d["scenario_why"] = f.why;
              rows.append(d);
            }(),
            ...);
      },
      fields);
}

template <class S>
std::string repr_fields(const S& s, const char* name, const auto& fields) {
  std::string out = std::string(name) + "(";
  bool first = true;
  std::apply(
      [&](const auto&... f) {
        ((out += (first ? "" : ", ") + std::string(f.name) + "=" +
                 std::string(py::repr(py::cast(s.*(f.member)))),
          first = false),
         ...);
      },
      fields);
  return out + ")";
}

// An engine enum with the names of settings_fields.hpp.
template <class E>
void bind_enum(py::module_& m, const char* name, const char* doc) {
  py::enum_<E> e(m, name, doc);
  for (std::size_t i = 0; i < std::size(EnumNames<E>::names); ++i) {
    e.value(EnumNames<E>::names[i], static_cast<E>(i));
  }
}

// Settings(field=value, ...): the defaults with the named fields set (the checks of the fields'
// setters, an unknown name an AttributeError).
template <class S>
S from_kwargs(const py::kwargs& kw) {
  py::object o = py::cast(S{});
  for (auto item : kw) {
    if (!py::hasattr(o, item.first)) {
      throw py::attribute_error("no setting " + std::string(py::str(item.first)));
    }
    py::setattr(o, item.first, item.second);
  }
  return o.cast<S>();
}
const char* kKwargsDoc = "the defaults, with the fields named by keyword arguments set";

}  // namespace

void bind_settings(py::module_& m) {
  // The constants of run/constants.hpp, by upper-case name, in compacta.constants (and the
  // ballistic solid fraction also as compacta.BALLISTIC_SOLID_FRACTION, its first name).
  py::module_ constants = m.def_submodule(
      "constants", "the constants of the runs (run/constants.hpp), defined once in C++");
  for (const NamedConstant& c : kConstants) {
    std::string name = c.name;
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::toupper(ch)); });
    constants.attr(name.c_str()) = c.value;
  }
  m.attr("BALLISTIC_SOLID_FRACTION") = kBallisticSolidFraction;
  m.def("settings_json", &settings_json,
        "the text of `compacta settings --json`: the scenario keys' defaults and the constants "
        "(analysis/compacta_analysis/compacta_defaults.json)");

  bind_enum<RollingLaw>(m, "RollingLaw",
                        "which normal force bounds the rolling torque: load |T_r| <= mu_r rbar "
                        "(R_n + F_c) (M8), neck mu_r rbar min(R_n + F_c, F_c) on necked "
                        "contacts only (M8b)");
  bind_enum<NeckFormation>(m, "NeckFormation",
                           "when a pair acquires the neck that carries F_c: on_contact (when it "
                           "touches under compression) or within_range (every pair with gap "
                           "below d_c)");
  bind_enum<SweepOrder>(m, "SweepOrder", "order in which a Gauss-Seidel sweep visits the rows");
  bind_enum<SolverMethod>(m, "SolverMethod", "which sweep solves the contact problem");
  bind_enum<SolverAcceleration>(m, "SolverAcceleration",
                                "acceleration of the sweeps (the same solutions)");

  py::class_<Material> material_cls(
      m, "Material",
      "contact law parameters of one pair of surfaces (docs/physics.md "
      "§4); keyword arguments set fields by name");
  material_cls.def(py::init(&from_kwargs<Material>), kKwargsDoc);
  bind_fields(material_cls, material_fields, "particles.|floor.|piston_wall.");
  material_cls.def("__repr__",
                   [](const Material& s) { return repr_fields(s, "Material", material_fields); });

  py::class_<SolverSettings> solver_cls(
      m, "SolverSettings",
      "the contact solver: nonlinear Gauss-Seidel (docs/physics.md "
      "§5)");
  solver_cls.def(py::init(&from_kwargs<SolverSettings>), kKwargsDoc);
  bind_fields(solver_cls, solver_fields, "");
  solver_cls.def("__repr__", [](const SolverSettings& s) {
    return repr_fields(s, "SolverSettings", solver_fields);
  });

  py::class_<WorldSettings> world_settings_cls(m, "WorldSettings",
                                               "settings of a World, fixed when it is made");
  world_settings_cls.def(py::init(&from_kwargs<WorldSettings>), kKwargsDoc);
  bind_fields(world_settings_cls, world_fields, "");
  world_settings_cls.def("__repr__", [](const WorldSettings& s) {
    return repr_fields(s, "WorldSettings", world_fields);
  });
  m.def(
      "engine_settings",
      [] {
        py::list rows;
        append_rows<Material>(rows, "Material", material_fields);
        append_rows<SolverSettings>(rows, "SolverSettings", solver_fields);
        append_rows<WorldSettings>(rows, "WorldSettings", world_fields);
        return rows;
      },
      "every engine setting: struct, name, type, unit, default (the engine's), range, help, "
      "scenario key, scenario_default (a scenario's) and scenario_why (why it differs)");
}

}  // namespace compacta::python
