// compacta._core, the runs: Scenario (keys read and written with the checks of the TOML
// parser), load/parse, scenario_keys(), the run with its callback (_run, _resume; the Python
// side in compacta/__init__.py), the compaction box of a scenario, measurements and sigma~.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <toml++/toml.h>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "measure.hpp"
#include "packing_setup.hpp"
#include "runner.hpp"
#include "scenario_io.hpp"
#include "scenario_keys.hpp"
#include "setup_check.hpp"

namespace compacta::python {
namespace {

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
  // Set, as a file's key is (line 0: no file): the defaults that follow other keys leave it.
  if (error.empty()) s.key_lines[path] = 0;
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

}  // namespace

void bind_runs(py::module_& m) {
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

}  // namespace compacta::python
