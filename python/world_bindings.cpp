// compacta._core, the World: construction from WorldSettings, disks, walls and the piston,
// drives, stepping, per-body reads, the step and run statistics, the state as bytes. The state
// arrays and contacts() are in arrays.cpp.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <sstream>
#include <string>

#include "bindings.hpp"
#include "world.hpp"

namespace compacta::python {
namespace {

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

void bind_world(py::module_& m) {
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
  bind_world_arrays(m, world);
}

}  // namespace compacta::python
