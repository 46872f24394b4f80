// compacta._core, the World3 (3D): construction from WorldSettings and L_z, spheres, planes and
// the piston, drives, stepping, per-body reads, the contacts of the last step as ContactView3,
// the step and run statistics. The state arrays are in arrays.cpp.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "bindings.hpp"
#include "contact_law_3d.hpp"
#include "world_3d.hpp"

namespace compacta::python {
namespace {

const char* kWorld3Doc = R"(A 3D Contact Dynamics world: rigid spheres, fixed planes and a piston.

y is vertical as in 2D: gravity WorldSettings.gravity = (g_x, g_y) acts as (g_x, g_y, 0), the
piston is a horizontal plane moving along y. Periodic in x as WorldSettings.periodic_x /
period_x, and in z with L_z = period_z > 0 (World3(settings, period_z)). Vectors are
(x, y, z) 3-tuples (any sequence of three numbers in, numpy arrays too); orientations are
unit quaternions (w, x, y, z), the scalar part first.

Units are the user's (docs/physics.md §1; the default r = 1, rho = 1, F_c = 1). Bodies are
numbered in the order they are added (spheres, planes and pistons share one index space);
every method takes and returns these indices.

State arrays (positions, orientations, velocities, angular_velocities, radii, masses,
inertias, kinds) are read-only numpy views of the engine's own arrays, indexed by body, valid
until the next add_*; w.positions[w.spheres] gives the spheres only. contacts() returns
copies.

Not done yet in 3D, refused with ValueError when the World3 is made: solver.method other
than sequential, solver.acceleration other than none; there is no save_state/load_state.

Example::

    import compacta
    ws = compacta.WorldSettings(time_step=1e-3, gravity=(0.0, -1.0))
    w = compacta.World3(ws, period_z=0.0)
    w.add_plane(point=(0, 0, 0), normal=(0, 1, 0),
                material=compacta.Material(friction=0.5, torsion_friction=0.1))
    s = w.add_sphere(position=(0, 1, 0), angular_velocity=(0, 2, 0))
    w.step(1000)
    print(w.angular_velocities[s], w.contacts()[0].torque_o)
)";

}  // namespace

void bind_world3(py::module_& m) {
  m.attr("CONTACT_TWISTING") = static_cast<int>(kTwisting);

  py::class_<ContactView3>(m, "ContactView3",
                           "a contact of the last step (a copy); forces and torques act on body "
                           "b, their opposite on a")
      .def_property_readonly(
          "a", [](const ContactView3& c) { return c.a.index; }, "first body")
      .def_property_readonly(
          "b", [](const ContactView3& c) { return c.b.index; }, "second body")
      .def_readonly("normal", &ContactView3::normal, "unit normal from a to b")
      .def_readonly("point", &ContactView3::point,
                    "contact point, midway across the gap, in b's periodic image frame of a "
                    "[length]")
      .def_readonly("gap", &ContactView3::gap, "gap h at the start of the step [length]")
      .def_readonly("force_n", &ContactView3::force_n, "normal force R_n, compressive > 0 [force]")
      .def_readonly("force_t", &ContactView3::force_t,
                    "tangential force R_t, in the tangent plane [force]")
      .def_readonly("torque_r", &ContactView3::torque_r,
                    "rolling torque T_r, in the tangent plane [force length]")
      .def_readonly("torque_o", &ContactView3::torque_o,
                    "torsion torque T_o about the normal [force length]")
      .def_readonly("state", &ContactView3::state,
                    "bits CONTACT_CLOSED | CONTACT_SLIDING | CONTACT_ROLLING | CONTACT_TWISTING")
      .def_readonly("neck", &ContactView3::neck, "a cohesive neck joins the pair")
      .def("__repr__", [](const ContactView3& c) {
        return "ContactView3(a=" + std::to_string(c.a.index) + ", b=" + std::to_string(c.b.index) +
               ", force_n=" + py::repr(py::float_(c.force_n)).cast<std::string>() +
               ", state=" + std::to_string(int{c.state}) + ")";
      });

  py::class_<World3> world(m, "World3", kWorld3Doc);
  world
      .def(py::init<const WorldSettings&, double>(),
           py::arg_v("settings", WorldSettings{}, "WorldSettings()"), py::arg("period_z") = 0.0,
           "a 3D world; period_z > 0 makes it periodic in z with L_z = period_z [length]")
      .def(
          "add_sphere",
          [](World3& w, Vec3 position, double radius, double density, Vec3 velocity,
             Vec3 angular_velocity, Quaternion orientation) {
            return w
                .add_sphere({.position = position,
                             .radius = radius,
                             .density = density,
                             .velocity = velocity,
                             .angular_velocity = angular_velocity,
                             .orientation = orientation})
                .index;
          },
          py::arg("position"), py::arg("radius") = 1.0, py::arg("density") = 1.0,
          py::arg("velocity") = Vec3{}, py::arg("angular_velocity") = Vec3{},
          py::arg("orientation") = Quaternion{},
          "adds a sphere: centre [length], radius r [length], density rho [mass/length^3] (m = "
          "4/3 pi rho r^3, I = 2/5 m r^2), velocity [length/time], angular velocity [1/time], "
          "orientation (w, x, y, z) [1] (normalised); returns its body index")
      .def(
          "add_plane",
          [](World3& w, Vec3 point, Vec3 normal, const Material& material) {
            return w.add_plane({.point = point, .normal = normal, .material = material}).index;
          },
          py::arg("point") = Vec3{}, py::arg("normal") = Vec3{0.0, 1.0, 0.0},
          py::arg_v("material", Material{}, "Material()"),
          "adds a fixed infinite plane through point [length] with normal pointing to the "
          "particles' side (normalised; horizontal when x or z is periodic), with its "
          "plane-particle Material; returns its body index")
      .def(
          "add_piston",
          [](World3& w, double y, double mass, PistonDrive drive, double force, double velocity,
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
          "adds the piston: a horizontal plane at height y [length] of mass M_p [mass] pressing "
          "down (normal -y), driven by a downward force F = sigma L_x L_z [force] or a vertical "
          "velocity [length/time]; returns its body index")
      .def(
          "set_external_force",
          [](World3& w, std::uint32_t b, Vec3 force, Vec3 torque) {
            w.set_external_force(body(w, b), force, torque);
          },
          py::arg("body"), py::arg("force"), py::arg("torque") = Vec3{},
          "constant external force [force] and torque [force length] on a body, besides gravity")
      .def(
          "set_piston_force",
          [](World3& w, std::uint32_t b, double f) { w.set_piston_force(body(w, b), f); },
          py::arg("piston"), py::arg("force"),
          "stress control: a downward force F = sigma L_x L_z [force] on the piston")
      .def(
          "set_piston_velocity",
          [](World3& w, std::uint32_t b, double v) { w.set_piston_velocity(body(w, b), v); },
          py::arg("piston"), py::arg("velocity_y"),
          "strain control: the piston moves at v_y [length/time] (negative compresses)")
      .def(
          "set_velocity",
          [](World3& w, std::uint32_t b, Vec3 v, Vec3 omega) {
            w.set_velocity(body(w, b), v, omega);
          },
          py::arg("body"), py::arg("velocity"), py::arg("angular_velocity") = Vec3{},
          "sets a body's velocity [length/time] and angular velocity [1/time]")
      .def("form_necks", &World3::form_necks, py::arg("max_gap"),
           "gives a neck to every cohesive pair whose gap is below max_gap [length] (< d_c); "
           "returns the number formed")
      .def(
          "step",
          [](World3& w, int steps) {
            py::gil_scoped_release release;
            for (int k = 0; k < steps; ++k) w.step();
            return w.last_step();
          },
          py::arg("steps") = 1,
          "advances by `steps` time steps of dt (implicit Euler, nonlinear Gauss-Seidel); "
          "returns the StepStats of the last one")
      .def_property_readonly("time", &World3::time, "t [time]")
      .def_property_readonly("settings", &World3::settings, py::return_value_policy::copy,
                             "a copy of the WorldSettings (fixed at construction)")
      .def_property_readonly(
          "period_z", [](const World3& w) { return w.box().period_z; },
          "L_z [length] (0: not periodic in z)")
      .def_property_readonly("body_count", &World3::body_count)
      .def(
          "position", [](const World3& w, std::uint32_t b) { return w.position(body(w, b)); },
          py::arg("body"), "centre (planes: a point on the plane, the piston (0, y, 0)) [length]")
      .def(
          "orientation", [](const World3& w, std::uint32_t b) { return w.orientation(body(w, b)); },
          py::arg("body"), "unit quaternion (w, x, y, z) [1]")
      .def(
          "velocity", [](const World3& w, std::uint32_t b) { return w.velocity(body(w, b)); },
          py::arg("body"), "velocity [length/time]")
      .def(
          "angular_velocity",
          [](const World3& w, std::uint32_t b) { return w.angular_velocity(body(w, b)); },
          py::arg("body"), "angular velocity, world frame [1/time]")
      .def(
          "mass", [](const World3& w, std::uint32_t b) { return w.mass(body(w, b)); },
          py::arg("body"), "[mass]")
      .def(
          "inertia", [](const World3& w, std::uint32_t b) { return w.inertia(body(w, b)); },
          py::arg("body"), "moment of inertia I = 2/5 m r^2 (0 for planes) [mass length^2]")
      .def(
          "radius", [](const World3& w, std::uint32_t b) { return w.radius(body(w, b)); },
          py::arg("body"), "r (0 for planes and the piston) [length]")
      .def("contacts", &World3::contacts,
           "the contacts of the last step, a list of ContactView3 (copies; forces are impulses "
           "/ dt)")
      .def(
          "contact_force_on",
          [](const World3& w, std::uint32_t b) { return w.contact_force_on(body(w, b)); },
          py::arg("body"), "sum of the contact forces of the last step on the body [force]")
      .def(
          "contact_torque_on",
          [](const World3& w, std::uint32_t b) { return w.contact_torque_on(body(w, b)); },
          py::arg("body"),
          "sum of the torques of the last step's contacts on the body about its centre "
          "[force length]")
      .def_property_readonly("run_stats", &World3::run_stats, py::return_value_policy::copy)
      .def_property_readonly("last_step", &World3::last_step, py::return_value_policy::copy);
  bind_world3_arrays(world);
}

}  // namespace compacta::python
