// The parts of the extension compacta._core (docs/python.md), one file per concern, each adding
// its classes and functions to the module; compacta_module.cpp calls them in the order below (a
// class is bound before the signatures and default arguments that name it):
//   settings_bindings.cpp  the engine's settings (enums, Material, SolverSettings,
//                          WorldSettings from src/settings_fields.hpp), the constants
//   world_bindings.cpp     World: bodies, drives, stepping, per-body reads, state bytes
//   arrays.cpp             numpy views of the World's state arrays, the contact arrays
//   run_bindings.cpp       scenarios, runs, the compaction box, measurements
#pragma once

#include <pybind11/pybind11.h>

#include "vec2.hpp"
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

namespace compacta::python {

void bind_settings(py::module_& m);
void bind_world(py::module_& m);
// The state-array properties and contacts() of the World class bound by bind_world.
void bind_world_arrays(py::module_& m, py::class_<World>& world);
void bind_runs(py::module_& m);

// The body of index `index` (IndexError if there is none).
inline BodyId body(const World& w, std::uint32_t index) {
  if (index >= w.body_count()) throw py::index_error("no body " + std::to_string(index));
  return BodyId{index};
}

}  // namespace compacta::python
