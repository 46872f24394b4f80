// compacta._core, the World's and the World3's arrays: the state (positions, velocities, angles
// or orientations, radii, masses, ...) as read-only numpy views of the engine's own arrays of
// structs, no copies; the World's contacts of the last step as arrays (copies).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <vector>

#include "bindings.hpp"
#include "world.hpp"
#include "world_3d.hpp"

namespace compacta::python {
namespace {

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

}  // namespace

void bind_world_arrays(py::module_& m, py::class_<World>& world) {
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

  world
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
      .def("contacts", &contact_arrays, "the contacts of the last step (Contacts, copies)");
}

void bind_world3_arrays(py::class_<World3>& world) {
  world
      .def_property_readonly(
          "spheres",
          [](py::object self) {
            const auto& s = self.cast<const World3&>().bodies().spheres;
            return view(self, py::dtype::of<std::uint32_t>(), {static_cast<py::ssize_t>(s.size())},
                        {sizeof(std::uint32_t)}, s.data());
          },
          "body indices of the spheres, ascending (uint32 view)")
      .def_property_readonly(
          "positions",
          [](py::object self) {
            const auto& p = self.cast<const World3&>().bodies().pose;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(p.size()), 3},
                        {sizeof(BodyPose3), sizeof(double)}, p.empty() ? nullptr : &p[0].x);
          },
          "centres (planes: a point on the plane, the piston (0, y, 0)) [length], shape (bodies, "
          "3), a view")
      .def_property_readonly(
          "orientations",
          [](py::object self) {
            const auto& p = self.cast<const World3&>().bodies().pose;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(p.size()), 4},
                        {sizeof(BodyPose3), sizeof(double)}, p.empty() ? nullptr : &p[0].q);
          },
          "unit quaternions (w, x, y, z) [1], shape (bodies, 4), a view")
      .def_property_readonly(
          "velocities",
          [](py::object self) {
            const auto& v = self.cast<const World3&>().bodies().velocity;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size()), 3},
                        {sizeof(BodyVelocity3), sizeof(double)}, v.empty() ? nullptr : &v[0].v);
          },
          "velocities [length/time], shape (bodies, 3), a view")
      .def_property_readonly(
          "angular_velocities",
          [](py::object self) {
            const auto& v = self.cast<const World3&>().bodies().velocity;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size()), 3},
                        {sizeof(BodyVelocity3), sizeof(double)}, v.empty() ? nullptr : &v[0].w);
          },
          "angular velocities, world frame [1/time], shape (bodies, 3), a view")
      .def_property_readonly(
          "radii",
          [](py::object self) {
            const auto& v = self.cast<const World3&>().bodies().mass;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size())},
                        {sizeof(BodyMass3)}, v.empty() ? nullptr : &v[0].radius);
          },
          "radii [length] (0 for planes and the piston), shape (bodies,), a view")
      .def_property_readonly(
          "masses",
          [](py::object self) {
            const auto& v = self.cast<const World3&>().bodies().info;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size())},
                        {sizeof(BodyInfo3)}, v.empty() ? nullptr : &v[0].mass);
          },
          "masses [mass] (0 for planes), shape (bodies,), a view")
      .def_property_readonly(
          "inertias",
          [](py::object self) {
            const auto& v = self.cast<const World3&>().bodies().info;
            return view(self, py::dtype::of<double>(), {static_cast<py::ssize_t>(v.size())},
                        {sizeof(BodyInfo3)}, v.empty() ? nullptr : &v[0].inertia);
          },
          "moments of inertia I = 2/5 m r^2 [mass length^2] (0 for planes), shape (bodies,), a "
          "view")
      .def_property_readonly(
          "kinds",
          [](py::object self) {
            const auto& v = self.cast<const World3&>().bodies().info;
            return view(self, py::dtype::of<std::uint8_t>(), {static_cast<py::ssize_t>(v.size())},
                        {sizeof(BodyInfo3)}, v.empty() ? nullptr : &v[0].kind);
          },
          "BodyKind of each body as uint8 (0 disk: a sphere, 1 wall: a plane, 2 piston), a view");
}

}  // namespace compacta::python
