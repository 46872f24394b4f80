// compacta._core: the engine (World and its settings) and the runs (scenarios, run_scenario) for
// Python (docs/python.md). The settings' properties and docstrings come from the field list of
// src/settings_fields.hpp; the scenario keys from run/scenario_keys.cpp. State arrays are numpy
// views of the World's own arrays (read-only, valid until the next add_*); contact arrays are
// copies (forces are impulses over Δt).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <toml++/toml.h>
#include <algorithm>
#include <cctype>
#include <cstddef>
#include <deque>
#include <iterator>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "constants.hpp"
#include "measure.hpp"
#include "packing_setup.hpp"
#include "runner.hpp"
#include "scenario_io.hpp"
#include "scenario_keys.hpp"
#include "settings_fields.hpp"
#include "settings_listing.hpp"
#include "setup_check.hpp"
#include "version.hpp"
#include "world.hpp"

namespace py = pybind11;

// Vec2 ↔ a pair of floats (tuple out; any sequence of two numbers in).
namespace pybind11::detail {
template <>
struct type_caster<compacta::Vec2> {
  PYBIND11_TYPE_CASTER(compacta::Vec2, const_name("tuple[float, float]"));
  bool load(handle src, bool) {
    if (!isinstance<sequence>(src) || isinstance<str>(src)) return false;
    const auto seq = reinterpret_borrow<sequence>(src);
    if (seq.size() != 2) return false;
    try {
      value.x = seq[0].cast<double>();
      value.y = seq[1].cast<double>();
    } catch (const cast_error&) {
      return false;
    }
    return true;
  }
  static handle cast(compacta::Vec2 v, return_value_policy, handle) {
    return make_tuple(v.x, v.y).release();
  }
};
}  // namespace pybind11::detail

namespace compacta {
namespace {

// Docstrings live as long as the module.
const char* keep(std::string s) {
  static std::deque<std::string> store;
  store.push_back(std::move(s));
  return store.back().c_str();
}

std::string range_text(double lo, double hi) {
  if (lo == -settings_detail::kInf && hi == settings_detail::kInf) return "";
  if (lo == 0.0 && hi == 0.0) return "";  // not a number
  std::ostringstream o;
  o << ", range [" << lo << ", ";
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
                                range_text(f.lo, f.hi) + ".";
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
                const std::string name = f.name;
                cls.def_property(
                    f.name, [member](const S& s) { return s.*member; },
                    [member, lo, hi, name](S& s, T v) {
                      const auto x = static_cast<double>(v);
                      if (!(lo == 0.0 && hi == 0.0) && !(x >= lo && x <= hi)) {
                        throw py::value_error(name + " = " + std::string(py::repr(py::cast(v))) +
                                              " out of the" +
                                              range_text(lo, hi).substr(std::min<std::size_t>(
                                                  1, range_text(lo, hi).size())));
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

BodyId body(const World& w, std::uint32_t index) {
  if (index >= w.body_count()) throw py::index_error("no body " + std::to_string(index));
  return BodyId{index};
}

// A read-only numpy view into an array of structs owned by `owner`.
py::array view(const py::object& owner, const py::dtype& dtype, std::vector<py::ssize_t> shape,
               std::vector<py::ssize_t> strides, const void* data) {
  py::array a(dtype, std::move(shape), std::move(strides), data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

struct ContactArrays {
  py::array_t<std::uint32_t> a, b;
  py::array_t<double> normal, point, gap, force_n, force_t, torque_r;
  py::array_t<std::uint8_t> state;
  py::array_t<bool> neck;
};

ContactArrays contact_arrays(const World& w) {
  const std::vector<ContactView> cs = w.contacts();
  const auto m = static_cast<py::ssize_t>(cs.size());
  ContactArrays c{py::array_t<std::uint32_t>(m),
                  py::array_t<std::uint32_t>(m),
                  py::array_t<double>({m, py::ssize_t{2}}),
                  py::array_t<double>({m, py::ssize_t{2}}),
                  py::array_t<double>(m),
                  py::array_t<double>(m),
                  py::array_t<double>(m),
                  py::array_t<double>(m),
                  py::array_t<std::uint8_t>(m),
                  py::array_t<bool>(m)};
  auto a = c.a.mutable_unchecked<1>();
  auto b = c.b.mutable_unchecked<1>();
  auto n = c.normal.mutable_unchecked<2>();
  auto p = c.point.mutable_unchecked<2>();
  auto h = c.gap.mutable_unchecked<1>();
  auto fn = c.force_n.mutable_unchecked<1>();
  auto ft = c.force_t.mutable_unchecked<1>();
  auto tr = c.torque_r.mutable_unchecked<1>();
  auto st = c.state.mutable_unchecked<1>();
  auto nk = c.neck.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < m; ++k) {
    const ContactView& v = cs[static_cast<std::size_t>(k)];
    a(k) = v.a.index;
    b(k) = v.b.index;
    n(k, 0) = v.normal.x;
    n(k, 1) = v.normal.y;
    p(k, 0) = v.point.x;
    p(k, 1) = v.point.y;
    h(k) = v.gap;
    fn(k) = v.force_n;
    ft(k) = v.force_t;
    tr(k) = v.torque_r;
    st(k) = v.state;
    nk(k) = v.neck;
  }
  return c;
}

const ScenarioKey& find_key(const std::string& path) {
  for (const ScenarioKey& k : scenario_keys()) {
    if (k.path == path) return k;
  }
  throw py::key_error("no scenario key " + path);
}

py::object scenario_get(const Scenario& s, const std::string& path) {
  const ScenarioKey& k = find_key(path);
  const std::string text = k.write(s);
  if (k.type == "float") return py::float_(std::stod(text));
  if (k.type == "integer") return py::int_(std::stoull(text));
  if (k.type == "boolean") return py::bool_(text == "true");
  return py::str(scenario_value(s, path));
}

void scenario_set(Scenario& s, const std::string& path, const py::handle& value) {
  const ScenarioKey& k = find_key(path);
  std::string error;
  if (py::isinstance<py::bool_>(value)) {
    error = k.read(s, toml::value<bool>(value.cast<bool>()));
  } else if (py::isinstance<py::int_>(value)) {
    error = k.read(s, toml::value<std::int64_t>(value.cast<std::int64_t>()));
  } else if (py::isinstance<py::float_>(value)) {
    error = k.read(s, toml::value<double>(value.cast<double>()));
  } else if (py::isinstance<py::str>(value)) {
    error = k.read(s, toml::value<std::string>(value.cast<std::string>()));
  } else {
    error = "expected a bool, int, float or str";
  }
  if (!error.empty()) {
    throw ScenarioError({ScenarioIssue{.file = s.source_file.empty() ? "<python>" : s.source_file,
                                       .line = 0,
                                       .key = path,
                                       .message = error}});
  }
}

void check(const Scenario& s) {
  const std::vector<ScenarioIssue> issues = check_setup(s);
  if (!issues.empty()) throw ScenarioError(issues);
}

int run(const Scenario& s, const std::string& out_dir, const py::object& on_step, bool quiet) {
  check(s);
  RunOptions o;
  o.out_dir = out_dir;
  o.quiet = quiet;
  o.progress = false;
  // The callback is held here (with the GIL); the run's copies of the options hold a pointer.
  py::function f;
  if (!on_step.is_none()) {
    f = on_step;
    const py::function* fp = &f;
    o.on_step = [fp](const World& w, const RunStep& st) {
      py::gil_scoped_acquire gil;
      const py::object r = (*fp)(py::cast(&w, py::return_value_policy::reference), st);
      return r.is_none() || r.cast<bool>();
    };
  }
  py::gil_scoped_release release;
  return run_scenario(s, o);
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

const char* kWorldDoc = R"(A 2D Contact Dynamics world: rigid disks, fixed walls and a piston.

Units are the user's (docs/physics.md §1; the default r = 1, rho = 1, F_c = 1). Bodies are
numbered in the order they are added (disks, walls and pistons share one index space); every
method takes and returns these indices.

State arrays (positions, velocities, angles, angular_velocities, radii, masses, inertias,
kinds) are read-only numpy views of the engine's own arrays, indexed by body, valid until
the next add_*; w.positions[w.disks] gives the disks only. contacts() returns copies.

The settings are fixed when the World is made (World(settings)); w.settings is a copy.

Example::

    import compacta
    ws = compacta.WorldSettings(time_step=1e-3, gravity=(0.0, -1.0))
    ws.particle_material.friction = 0.3
    w = compacta.World(ws)
    w.add_wall(point=(0, 0), normal=(0, 1))
    d = w.add_disk(position=(0, 1), radius=1.0)
    w.step(1000)
    print(w.positions[d], w.contacts().force_n)
)";

}  // namespace
}  // namespace compacta

PYBIND11_MODULE(_core, m) {
  using namespace compacta;
  m.doc() = "compacta: Contact Dynamics of cohesive powder compaction (the engine and the runs)";
  m.attr("__version__") = version();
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

  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);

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
  py::enum_<PistonDrive>(m, "PistonDrive", "stress control (force) or strain control (velocity)")
      .value("force", PistonDrive::force)
      .value("velocity", PistonDrive::velocity);
  py::enum_<BodyKind>(m, "BodyKind")
      .value("disk", BodyKind::disk)
      .value("wall", BodyKind::wall)
      .value("piston", BodyKind::piston);
  m.attr("CONTACT_OPEN") = static_cast<int>(kOpen);
  m.attr("CONTACT_CLOSED") = static_cast<int>(kClosed);
  m.attr("CONTACT_SLIDING") = static_cast<int>(kSliding);
  m.attr("CONTACT_ROLLING") = static_cast<int>(kRolling);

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
  py::class_<StepStats>(m, "StepStats", "the solver's report of one step")
      .def_readonly("sweeps", &StepStats::sweeps)
      .def_readonly("residual", &StepStats::residual, "sum|dR|/sum|R| of the last sweep [1]")
      .def_readonly("converged", &StepStats::converged)
      .def_readonly("contacts", &StepStats::contacts, "rows of the contact problem")
      .def_readonly("closed", &StepStats::closed, "rows held closed")
      .def_readonly("necks_formed", &StepStats::necks_formed)
      .def_readonly("necks_broken", &StepStats::necks_broken)
      .def_readonly("alert", &StepStats::alert, "lower bound of the alert distances [length]")
      .def_readonly("law_residual_max", &StepStats::law_residual_max)
      .def_readonly("law_residual_mean", &StepStats::law_residual_mean);
  py::class_<RunStats>(m, "RunStats", "totals since the World was made")
      .def_readonly("steps", &RunStats::steps)
      .def_readonly("steps_at_cap", &RunStats::steps_at_cap, "steps that stopped at max_sweeps")
      .def_readonly("sweeps", &RunStats::sweeps)
      .def_readonly("max_sweeps_in_a_step", &RunStats::max_sweeps_in_a_step)
      .def_readonly("max_residual", &RunStats::max_residual)
      .def_readonly("max_law_residual", &RunStats::max_law_residual)
      .def_readonly("necks_formed", &RunStats::necks_formed)
      .def_readonly("necks_broken", &RunStats::necks_broken);

  py::class_<ContactArrays>(m, "Contacts",
                            "the contacts of the last step as arrays (copies), one entry per "
                            "row; forces act on body b, their opposite on a")
      .def_readonly("a", &ContactArrays::a, "first body (uint32)")
      .def_readonly("b", &ContactArrays::b, "second body (uint32)")
      .def_readonly("normal", &ContactArrays::normal, "unit normal from a to b, shape (m, 2)")
      .def_readonly("point", &ContactArrays::point, "contact point [length], shape (m, 2)")
      .def_readonly("gap", &ContactArrays::gap, "gap h at the start of the step [length]")
      .def_readonly("force_n", &ContactArrays::force_n, "normal force R_n, compressive > 0 [force]")
      .def_readonly("force_t", &ContactArrays::force_t, "tangential force R_t along z x n [force]")
      .def_readonly("torque_r", &ContactArrays::torque_r, "rolling torque T_r [force length]")
      .def_readonly("state", &ContactArrays::state,
                    "bits CONTACT_CLOSED | CONTACT_SLIDING | CONTACT_ROLLING (uint8)")
      .def_readonly("neck", &ContactArrays::neck, "a cohesive neck joins the pair (bool)")
      .def("__len__", [](const ContactArrays& c) { return c.a.size(); });

  py::class_<World> world(m, "World", kWorldDoc);
  world
      .def(py::init<const WorldSettings&>(),
           py::arg_v("settings", WorldSettings{}, "WorldSettings()"))
      .def(
          "add_disk",
          [](World& w, Vec2 position, double radius, double density, Vec2 velocity,
             double angular_velocity, double angle) {
            return w
                .add_disk({.position = position,
                           .radius = radius,
                           .density = density,
                           .velocity = velocity,
                           .angular_velocity = angular_velocity,
                           .angle = angle})
                .index;
          },
          py::arg("position"), py::arg("radius") = 1.0, py::arg("density") = 1.0,
          py::arg("velocity") = Vec2{}, py::arg("angular_velocity") = 0.0, py::arg("angle") = 0.0,
          "adds a disk: centre [length], radius r [length], density rho [mass/length^2] (m = rho "
          "pi r^2, I = m r^2/2), velocity [length/time], angular velocity (counter-clockwise) "
          "[1/time], angle [rad]; returns its body index")
      .def(
          "add_wall",
          [](World& w, Vec2 point, Vec2 normal, const Material& material) {
            return w.add_wall({.point = point, .normal = normal, .material = material}).index;
          },
          py::arg("point") = Vec2{}, py::arg("normal") = Vec2{0.0, 1.0},
          py::arg_v("material", Material{}, "Material()"),
          "adds a fixed infinite line through point [length] with unit normal pointing to the "
          "particles' side, with its wall-particle Material; returns its body index")
      .def(
          "add_piston",
          [](World& w, double y, double mass, PistonDrive drive, double force, double velocity,
             bool feels_gravity, const Material& material) {
            return w
                .add_piston({.y = y,
                             .mass = mass,
                             .drive = drive,
                             .force = force,
                             .velocity = velocity,
                             .feels_gravity = feels_gravity,
                             .material = material})
                .index;
          },
          py::arg("y"), py::arg("mass") = 1.0, py::arg("drive") = PistonDrive::force,
          py::arg("force") = 0.0, py::arg("velocity") = 0.0, py::arg("feels_gravity") = true,
          py::arg_v("material", Material{}, "Material()"),
          "adds the piston: a horizontal wall at height y [length] of mass M_p [mass] pressing "
          "down (normal -y), driven by a downward force [force] or a vertical velocity "
          "[length/time]; returns its body index")
      .def(
          "set_external_force",
          [](World& w, std::uint32_t b, Vec2 force, double torque) {
            w.set_external_force(body(w, b), force, torque);
          },
          py::arg("body"), py::arg("force"), py::arg("torque") = 0.0,
          "constant external force [force] and torque [force length] on a body, besides gravity")
      .def(
          "set_piston_force",
          [](World& w, std::uint32_t b, double f) { w.set_piston_force(body(w, b), f); },
          py::arg("piston"), py::arg("force"),
          "stress control: a downward force F = sigma L_x [force] on the piston")
      .def(
          "set_piston_velocity",
          [](World& w, std::uint32_t b, double v) { w.set_piston_velocity(body(w, b), v); },
          py::arg("piston"), py::arg("velocity_y"),
          "strain control: the piston moves at v_y [length/time] (negative compresses)")
      .def(
          "set_velocity",
          [](World& w, std::uint32_t b, Vec2 v, double omega) {
            w.set_velocity(body(w, b), v, omega);
          },
          py::arg("body"), py::arg("velocity"), py::arg("angular_velocity") = 0.0,
          "sets a body's velocity [length/time] and angular velocity [1/time]")
      .def("form_necks", &World::form_necks, py::arg("max_gap"),
           "gives a neck to every cohesive pair whose gap is below max_gap [length] (< d_c); "
           "returns the number formed")
      .def(
          "step",
          [](World& w, int steps) {
            py::gil_scoped_release release;
            for (int k = 0; k < steps; ++k) w.step();
            return w.last_step();
          },
          py::arg("steps") = 1,
          "advances by `steps` time steps of dt (implicit Euler, nonlinear Gauss-Seidel); "
          "returns the StepStats of the last one")
      .def_property_readonly("time", &World::time, "t [time]")
      .def_property_readonly("settings", &World::settings, py::return_value_policy::copy,
                             "a copy of the WorldSettings (fixed at construction)")
      .def_property_readonly("body_count", &World::body_count)
      .def_property_readonly(
          "disks",
          [](py::object self) {
            const World& w = self.cast<const World&>();
            const auto& d = w.bodies().disks;
            return view(self, py::dtype::of<std::uint32_t>(), {static_cast<py::ssize_t>(d.size())},
                        {sizeof(std::uint32_t)}, d.data());
          },
          "body indices of the disks, ascending (uint32 view)")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            const auto& p = self.cast<const World&>().bodies().pose;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(p.size()), 2},
                        {sizeof(BodyPose), sizeof(double)}, p.data());
          },
          "centres (walls: a point on the line) [length], shape (bodies, 2), a view")
      .def_property_readonly(
          "angles",
          [](py::object self) {
            const auto& p = self.cast<const World&>().bodies().pose;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(p.size())},
                        {sizeof(BodyPose)}, p.empty() ? nullptr : &p[0].angle);
          },
          "orientations [rad], shape (bodies,), a view")
      .def_property_readonly(
          "velocities",
          [](py::object self) {
            const auto& v = self.cast<const World&>().bodies().velocity;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size()), 2},
                        {sizeof(BodyVelocity), sizeof(double)}, v.data());
          },
          "velocities [length/time], shape (bodies, 2), a view")
      .def_property_readonly(
          "angular_velocities",
          [](py::object self) {
            const auto& v = self.cast<const World&>().bodies().velocity;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size())},
                        {sizeof(BodyVelocity)}, v.empty() ? nullptr : &v[0].w);
          },
          "angular velocities, counter-clockwise [1/time], shape (bodies,), a view")
      .def_property_readonly(
          "radii",
          [](py::object self) {
            const auto& v = self.cast<const World&>().bodies().mass;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size())},
                        {sizeof(BodyMass)}, v.empty() ? nullptr : &v[0].radius);
          },
          "radii [length] (0 for walls and the piston), shape (bodies,), a view")
      .def_property_readonly(
          "masses",
          [](py::object self) {
            const auto& v = self.cast<const World&>().bodies().info;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size())},
                        {sizeof(BodyInfo)}, v.empty() ? nullptr : &v[0].mass);
          },
          "masses [mass] (0 for walls), shape (bodies,), a view")
      .def_property_readonly(
          "inertias",
          [](py::object self) {
            const auto& v = self.cast<const World&>().bodies().info;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size())},
                        {sizeof(BodyInfo)}, v.empty() ? nullptr : &v[0].inertia);
          },
          "moments of inertia [mass length^2] (0 for walls), shape (bodies,), a view")
      .def_property_readonly(
          "kinds",
          [](py::object self) {
            const auto& v = self.cast<const World&>().bodies().info;
            return view(self, py::dtype::of<std::uint8_t>(), {static_cast<py::ssize_t>(v.size())},
                        {sizeof(BodyInfo)}, v.empty() ? nullptr : &v[0].kind);
          },
          "BodyKind of each body as uint8 (0 disk, 1 wall, 2 piston), a view")
      .def(
          "position", [](const World& w, std::uint32_t b) { return w.position(body(w, b)); },
          py::arg("body"), "centre [length]")
      .def(
          "velocity", [](const World& w, std::uint32_t b) { return w.velocity(body(w, b)); },
          py::arg("body"), "velocity [length/time]")
      .def(
          "angular_velocity",
          [](const World& w, std::uint32_t b) { return w.angular_velocity(body(w, b)); },
          py::arg("body"), "angular velocity [1/time]")
      .def(
          "mass", [](const World& w, std::uint32_t b) { return w.mass(body(w, b)); },
          py::arg("body"), "[mass]")
      .def(
          "contact_force_on",
          [](const World& w, std::uint32_t b) { return w.contact_force_on(body(w, b)); },
          py::arg("body"), "sum of the contact forces of the last step on the body [force]")
      .def("contacts", &contact_arrays, "the contacts of the last step (Contacts, copies)")
      .def_property_readonly("run_stats", &World::run_stats, py::return_value_policy::copy)
      .def_property_readonly("last_step", &World::last_step, py::return_value_policy::copy)
      .def(
          "save_state",
          [](const World& w) {
            std::ostringstream out(std::ios::binary);
            w.write_state(out);
            return py::bytes(out.str());
          },
          "the complete state as bytes: a World with the same settings continues from it to "
          "the same bits (load_state)")
      .def(
          "load_state",
          [](World& w, const py::bytes& state) {
            std::istringstream in(std::string(state), std::ios::binary);
            w.read_state(in);
          },
          py::arg("state"), "replaces the state by one from save_state (validated)");

  // ---- Runs ----------------------------------------------------------------------------------
  py::class_<Scenario>(m, "Scenario",
                       "a compaction scenario (docs/formats.md): s['protocol.stress'] reads and "
                       "writes a key with the checks of the TOML parser; keys() lists them")
      .def(py::init<>(), "the defaults of every key")
      .def(py::init<const Scenario&>(), "a copy")
      .def("__getitem__", &scenario_get, py::arg("key"))
      .def("__setitem__", &scenario_set, py::arg("key"), py::arg("value"))
      .def("keys",
           [](const Scenario&) {
             std::vector<std::string> keys;
             for (const auto& k : scenario_keys()) keys.push_back(k.path);
             return keys;
           })
      .def("to_toml", &write_scenario, "the resolved scenario file (what a run writes)")
      .def("check", &check,
           "raises ScenarioError with what `compacta check` reports (packing built)")
      .def(
          "world_settings",
          [](const Scenario& s, double period_x) { return world_settings(s, period_x); },
          py::arg("period_x"), "the engine settings a run of it uses for a box of width L_x")
      .def_readonly("source_file", &Scenario::source_file)
      .def("__repr__", [](const Scenario& s) {
        return "<compacta.Scenario " + (s.source_file.empty() ? "" : s.source_file + " ") +
               scenario_value(s, "protocol.kind") + ">";
      });
  m.def("load_scenario", &read_scenario, py::arg("path"),
        "reads and validates a scenario file; raises ScenarioError with the command line's "
        "messages (file:line: key: message)");
  m.def("parse_scenario", &parse_scenario, py::arg("text"), py::arg("name") = "<string>",
        "parses scenario TOML text (relative paths from the current directory)");
  m.def(
      "scenario_keys",
      [] {
        py::list rows;
        const Scenario defaults;
        for (const auto& k : scenario_keys()) {
          py::dict d;
          d["key"] = k.path;
          d["type"] = k.type;
          d["unit"] = k.unit;
          d["default"] = scenario_get(defaults, k.path);
          d["help"] = k.help;
          rows.append(d);
        }
        return rows;
      },
      "every scenario key: key, type, unit, default, help");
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

  py::class_<RunStep>(m, "RunStep", "what a run's callback sees after each step")
      .def_readonly("step", &RunStep::step)
      .def_readonly("time", &RunStep::time, "[time]")
      .def_readonly("floor", &RunStep::floor, "body index of the floor")
      .def_readonly("piston", &RunStep::piston, "body index of the piston")
      .def_readonly("sigma_tilde_applied", &RunStep::sigma_tilde_applied,
                    "sigma~ = sigma r/F_c the protocol applies [1]")
      .def_readonly("level", &RunStep::level, "quasi-static level")
      .def_readonly("last", &RunStep::last, "the protocol has ended");
  m.def("_run", &run, py::arg("scenario"), py::arg("out"), py::arg("on_step") = py::none(),
        py::arg("quiet") = true,
        "runs the scenario into the folder out; on_step(world, RunStep) after every step (False "
        "stops the run, resumable); returns the exit status of `compacta run`");
  m.def(
      "_resume",
      [](const std::string& dir, bool quiet) {
        RunOptions o;
        o.out_dir = dir;
        o.resume = true;
        o.quiet = quiet;
        py::gil_scoped_release release;
        return run_in_folder(o);
      },
      py::arg("out"), py::arg("quiet") = true);

  py::class_<scenes::CompactionBox>(m, "CompactionBox", "the disks, floor and piston of a box")
      .def_readonly("disks", &scenes::CompactionBox::disks)
      .def_property_readonly("floor", [](const scenes::CompactionBox& b) { return b.floor.index; })
      .def_property_readonly("piston",
                             [](const scenes::CompactionBox& b) { return b.piston.index; });
  py::class_<BodyId>(m, "BodyId")
      .def_readonly("index", &BodyId::index)
      .def("__int__", [](BodyId b) { return b.index; })
      .def("__index__", [](BodyId b) { return b.index; });
  m.def(
      "compaction_world",
      [](const Scenario& s) {
        Packing packing;
        const std::vector<ScenarioIssue> issues = check_setup(s, &packing);
        if (!issues.empty()) throw ScenarioError(issues);
        auto w = std::make_unique<World>(world_settings(s, packing.period_x));
        const scenes::CompactionBox box = place_packing(*w, s, packing);
        return py::make_tuple(py::cast(std::move(w)), py::cast(box));
      },
      py::arg("scenario"),
      "(World, CompactionBox) as a run of the scenario starts: the packing placed, floor, "
      "piston resting on it (no drive yet), necks where disks touch; for protocols of your own");

  py::class_<Measurement>(m, "Measurement", "the observables a run records (docs/observables.md)")
      .def_readonly("time", &Measurement::time)
      .def_readonly("piston_y", &Measurement::piston_y)
      .def_readonly("piston_vy", &Measurement::piston_vy)
      .def_readonly("nu", &Measurement::nu, "solid fraction [1]")
      .def_readonly("volume_excess", &Measurement::volume_excess, "nu_max/nu - 1; -1 unknown")
      .def_readonly("sigma_xx", &Measurement::sigma_xx, "[force/length]")
      .def_readonly("sigma_yy", &Measurement::sigma_yy, "[force/length]")
      .def_readonly("sigma_xy", &Measurement::sigma_xy, "[force/length]")
      .def_readonly("sigma_piston", &Measurement::sigma_piston,
                    "force of the particles on the piston / L_x [force/length]")
      .def_readonly("z", &Measurement::z, "coordination number")
      .def_readonly("z_no_rattlers", &Measurement::z_no_rattlers)
      .def_readonly("contacts", &Measurement::contacts)
      .def_readonly("closed", &Measurement::closed)
      .def_readonly("necks", &Measurement::necks)
      .def_readonly("kinetic_energy", &Measurement::kinetic_energy);
  m.def(
      "measure",
      [](const World& w, const scenes::CompactionBox& box, double nu_max) {
        return measure(w, box, nu_max);
      },
      py::arg("world"), py::arg("box"), py::arg("nu_max") = 0.0,
      "the observables of a compaction box now (series.csv's quantities)");
  m.def("sigma_tilde", &sigma_tilde_of, py::arg("scenario"), py::arg("sigma"),
        "sigma~ = sigma r/F_c of the scenario (paper Eq. 3) [1]");
  m.def("sigma", &sigma_of, py::arg("scenario"), py::arg("sigma_tilde"),
        "sigma = sigma~ F_c/r [force/length]");
}
