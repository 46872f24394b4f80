// The parts of the extension compacta._core (docs/python.md), one file per concern, each adding
// its classes and functions to the module; compacta_module.cpp calls them in the order below (a
// class is bound before the signatures and default arguments that name it):
//   settings_bindings.cpp  the engine's settings (enums, Material, SolverSettings,
//                          WorldSettings from src/settings_fields.hpp), the constants
//   world_bindings.cpp     World: bodies, drives, stepping, per-body reads, state bytes
//   arrays.cpp             numpy views of the World's and the World3's state arrays, the
//                          contact arrays
//   world3_bindings.cpp    World3 (3D): spheres, planes, the piston, drives, stepping,
//                          per-body reads, the contacts as ContactView3
//   run_bindings.cpp       scenarios, runs, the compaction box, measurements
#pragma once

#include <pybind11/pybind11.h>

#include "quaternion.hpp"
#include "vec2.hpp"
#include "vec3.hpp"
#include "world.hpp"
#include "world_3d.hpp"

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

// Vec3 ↔ three floats, as Vec2 (tuple out; any sequence of three numbers in, numpy arrays too).
template <>
struct type_caster<compacta::Vec3> {
  PYBIND11_TYPE_CASTER(compacta::Vec3, const_name("tuple[float, float, float]"));
  bool load(handle src, bool) {
    if (!isinstance<sequence>(src) || isinstance<str>(src)) return false;
    const auto seq = reinterpret_borrow<sequence>(src);
    if (seq.size() != 3) return false;
    try {
      value.x = seq[0].cast<double>();
      value.y = seq[1].cast<double>();
      value.z = seq[2].cast<double>();
    } catch (const cast_error&) {
      return false;
    }
    return true;
  }
  static handle cast(compacta::Vec3 v, return_value_policy, handle) {
    return make_tuple(v.x, v.y, v.z).release();
  }
};

// Quaternion ↔ four floats (w, x, y, z): the scalar part first.
template <>
struct type_caster<compacta::Quaternion> {
  PYBIND11_TYPE_CASTER(compacta::Quaternion, const_name("tuple[float, float, float, float]"));
  bool load(handle src, bool) {
    if (!isinstance<sequence>(src) || isinstance<str>(src)) return false;
    const auto seq = reinterpret_borrow<sequence>(src);
    if (seq.size() != 4) return false;
    try {
      value.w = seq[0].cast<double>();
      value.v.x = seq[1].cast<double>();
      value.v.y = seq[2].cast<double>();
      value.v.z = seq[3].cast<double>();
    } catch (const cast_error&) {
      return false;
    }
    return true;
  }
  static handle cast(compacta::Quaternion q, return_value_policy, handle) {
    return make_tuple(q.w, q.v.x, q.v.y, q.v.z).release();
  }
};
}  // namespace pybind11::detail

namespace compacta::python {

void bind_settings(py::module_& m);
void bind_world(py::module_& m);
// The state-array properties and contacts() of the World class bound by bind_world.
void bind_world_arrays(py::module_& m, py::class_<World>& world);
void bind_world3(py::module_& m);
// The state-array properties of the World3 class bound by bind_world3.
void bind_world3_arrays(py::class_<World3>& world);
void bind_runs(py::module_& m);

// The body of index `index` of a World or a World3 (IndexError if there is none).
template <class AnyWorld>
BodyId body(const AnyWorld& w, std::uint32_t index) {
  if (index >= w.body_count()) throw py::index_error("no body " + std::to_string(index));
  return BodyId{index};
}

}  // namespace compacta::python
