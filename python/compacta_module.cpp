// compacta._core: the engine (World, World3 and their settings) and the runs (scenarios,
// run_scenario) for Python (docs/python.md), bound by concern in the files that bindings.hpp lists.
// The settings' properties and docstrings come from the field list of src/settings_fields.hpp; the
// scenario keys from run/scenario_keys.cpp. State arrays are numpy views of the World's own arrays
// (read-only, valid until the next add_*); contact arrays are copies (forces are impulses over
// Δt).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "scenario_io.hpp"
#include "version.hpp"

PYBIND11_MODULE(_core, m) {
  using namespace compacta;
  m.doc() = "compacta: Contact Dynamics of cohesive powder compaction (the engine and the runs)";
  m.attr("__version__") = version();
  py::register_exception<ScenarioError>(m, "ScenarioError", PyExc_ValueError);
  python::bind_settings(m);
  python::bind_world(m);
  python::bind_world3(m);
  python::bind_runs(m);
}
