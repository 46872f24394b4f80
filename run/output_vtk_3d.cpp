#include "output_vtk_3d.hpp"

#include <cmath>

#include "vtk_xml.hpp"

namespace compacta {

namespace {

using vtk_xml::append_array;

double component(Vec3 v, int c) {
  return c == 0 ? v.x : c == 1 ? v.y : v.z;
}

// b shifted by the whole periods that bring it nearest to `image` (the exact multiples keep b's
// coordinates exact).
Vec3 snapped(Vec3 b, Vec3 image, const Periodicity3& box) {
  if (box.x) b.x += box.period_x * std::round((image.x - b.x) / box.period_x);
  if (box.z) b.z += box.period_z * std::round((image.z - b.z) / box.period_z);
  return b;
}

}  // namespace

std::vector<ContactLine3> contact_lines(const World3& world) {
  const Bodies3& bodies = world.bodies();
  std::vector<ContactLine3> out;
  for (const ContactView3& c : world.contacts()) {
    if (!(c.state & kClosed) && !c.neck) continue;
    ContactLine3 line;
    line.contact = c;
    if (bodies.is_sphere(c.a.index)) {
      line.kind = ContactKind::disk_disk;
      line.from = world.position(c.a);
      const Vec3 image = line.from + (world.radius(c.a) + world.radius(c.b) + c.gap) * c.normal;
      line.to = snapped(world.position(c.b), image, world.box());
    } else {
      line.kind = bodies.info[c.a.index].kind == BodyKind::piston ? ContactKind::disk_piston
                                                                  : ContactKind::disk_wall;
      line.from = world.position(c.b);
      line.to = c.point;
    }
    out.push_back(line);
  }
  return out;
}

void write_particles_vtp(const World3& world, const std::string& path) {
  const Bodies3& bodies = world.bodies();
  const std::vector<std::uint32_t>& spheres = bodies.spheres;
  std::vector<long long> slot(bodies.size(), -1);  // body index → row of the point arrays
  for (std::size_t k = 0; k < spheres.size(); ++k) slot[spheres[k]] = static_cast<long long>(k);
  std::vector<long long> contacts(spheres.size(), 0), wall_contacts(spheres.size(), 0);
  for (const ContactLine3& l : contact_lines(world)) {
    const auto b = static_cast<std::size_t>(slot[l.contact.b.index]);
    if (l.kind == ContactKind::disk_disk) {
      ++contacts[static_cast<std::size_t>(slot[l.contact.a.index])];
      ++contacts[b];
    } else {
      ++wall_contacts[b];
    }
  }
  const std::size_t n = spheres.size();
  auto id = [&](std::size_t k) { return BodyId{spheres[k]}; };

  std::string out;
  vtk_xml::append_header(out, world.time());
  out += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" +
         std::to_string(n) + "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  append_array(out, "Float64", "radius", 1, n,
               [&](std::size_t k, int) { return world.radius(id(k)); });
  append_array(out, "Float64", "velocity", 3, n,
               [&](std::size_t k, int c) { return component(world.velocity(id(k)), c); });
  append_array(out, "Float64", "angular_velocity", 3, n,
               [&](std::size_t k, int c) { return component(world.angular_velocity(id(k)), c); });
  append_array(out, "Int32", "contact_count", 1, n,
               [&](std::size_t k, int) { return contacts[k]; });
  append_array(out, "Int32", "wall_contact_count", 1, n,
               [&](std::size_t k, int) { return wall_contacts[k]; });
  append_array(out, "Int32", "id", 1, n,
               [&](std::size_t k, int) { return static_cast<long long>(spheres[k]); });
  out += "      </PointData>\n";
  out += "      <CellData>\n      </CellData>\n";
  out += "      <Points>\n";
  append_array(out, "Float64", nullptr, 3, n,
               [&](std::size_t k, int c) { return component(world.position(id(k)), c); });
  out += "      </Points>\n";
  vtk_xml::append_cells(out, "Verts", n, 1);
  vtk_xml::append_footer(out);
  vtk_xml::write_atomically(path, out);
}

void write_contacts_vtp(const World3& world, const std::string& path) {
  const std::vector<ContactLine3> lines = contact_lines(world);
  const std::size_t n = lines.size();
  auto view = [&](std::size_t k) -> const ContactView3& { return lines[k].contact; };
  auto integer = [](auto v) { return static_cast<long long>(v); };

  std::string out;
  vtk_xml::append_header(out, world.time());
  out += "    <Piece NumberOfPoints=\"" + std::to_string(2 * n) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"" + std::to_string(n) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "      <PointData>\n      </PointData>\n";
  out += "      <CellData Scalars=\"force_n\" Vectors=\"force_t\">\n";
  append_array(out, "Float64", "force_n", 1, n,
               [&](std::size_t k, int) { return view(k).force_n; });
  append_array(out, "Float64", "force_t", 3, n,
               [&](std::size_t k, int c) { return component(view(k).force_t, c); });
  append_array(out, "Float64", "torque_r", 3, n,
               [&](std::size_t k, int c) { return component(view(k).torque_r, c); });
  append_array(out, "Float64", "torque_o", 1, n,
               [&](std::size_t k, int) { return view(k).torque_o; });
  append_array(out, "Float64", "gap", 1, n, [&](std::size_t k, int) { return view(k).gap; });
  append_array(out, "Int32", "neck", 1, n,
               [&](std::size_t k, int) { return integer(view(k).neck); });
  append_array(out, "Int32", "state", 1, n,
               [&](std::size_t k, int) { return integer(view(k).state); });
  append_array(out, "Int32", "kind", 1, n,
               [&](std::size_t k, int) { return integer(lines[k].kind); });
  append_array(out, "Int32", "body_a", 1, n,
               [&](std::size_t k, int) { return integer(view(k).a.index); });
  append_array(out, "Int32", "body_b", 1, n,
               [&](std::size_t k, int) { return integer(view(k).b.index); });
  out += "      </CellData>\n";
  out += "      <Points>\n";
  append_array(out, "Float64", nullptr, 3, 2 * n, [&](std::size_t p, int c) {
    const ContactLine3& l = lines[p / 2];
    return component(p % 2 == 0 ? l.from : l.to, c);
  });
  out += "      </Points>\n";
  vtk_xml::append_cells(out, "Lines", n, 2);
  vtk_xml::append_footer(out);
  vtk_xml::write_atomically(path, out);
}

}  // namespace compacta
