// ParaView output of a World3 state (issue 14): the 3D counterparts of write_particles_vtp and
// write_contacts_vtp (output_vtk.hpp), in the same format (ASCII VTK XML PolyData 1.0, shortest
// round-trip numbers, written to path.tmp and renamed: vtk_xml.hpp). The time series of a run is
// the same PvdSeries (output_vtk.hpp), which does not depend on the dimension.
// Every array, its unit and meaning: docs/formats-vtk-png.md ("3D").
#pragma once

#include <string>
#include <vector>

#include "output_vtk.hpp"
#include "world_3d.hpp"

namespace compacta {

// A contact of the 3D force network as the outputs draw it (kind: ContactKind of output_vtk.hpp,
// disk_disk standing for sphere–sphere, disk_wall for sphere–plane).
struct ContactLine3 {
  ContactView3 contact;
  ContactKind kind = ContactKind::disk_disk;
  // Sphere–sphere: the centre of a, and the centre of the periodic image of b the contact refers
  // to (x_a + (r_a + r_b + h) n, snapped to b's centre plus whole periods L_x x̂, L_z ẑ). Plane
  // or piston: the centre of the sphere (b) and the contact point (ContactView3::point, mid-gap).
  Vec3 from{}, to{};
};

// The contacts of the last step that are closed (kClosed) or carry a neck, in the engine's order.
std::vector<ContactLine3> contact_lines(const World3& world);

// One vertex per sphere at its centre, in body order. Point data: radius [length],
// velocity (3) [length/time], angular_velocity ω (3, world frame) [1/time], contact_count
// (sphere–sphere lines of contact_lines), wall_contact_count (plane and piston lines), id (body
// index).
void write_particles_vtp(const World3& world, const std::string& path);

// One line per contact of contact_lines. Cell data, acting on b: force_n R_n (compressive > 0)
// [force], force_t R_t (3, tangent plane) [force], torque_r T_r (3, tangent plane)
// [force·length], torque_o T_o (about n) [force·length], gap h [length], neck (0/1), state
// (ContactState bits, kTwisting included), kind (0 sphere–sphere, 1 sphere–plane, 2
// sphere–piston), body_a, body_b.
void write_contacts_vtp(const World3& world, const std::string& path);

}  // namespace compacta
