#include "output_vtk.hpp"

#include <cmath>
#include <filesystem>
#include <utility>

#include "vtk_xml.hpp"

namespace compacta {

namespace {

using vtk_xml::append_array;
using vtk_xml::append_cells;
using vtk_xml::append_footer;
using vtk_xml::append_header;
using vtk_xml::append_number;
using vtk_xml::append_xml_attribute;
using vtk_xml::write_atomically;

double component(Vec2 v, int c) {
  return c == 0 ? v.x : c == 1 ? v.y : 0.0;
}

}  // namespace

std::vector<ContactLine> contact_lines(const World& world) {
  const Bodies& bodies = world.bodies();
  const WorldSettings& ws = world.settings();
  std::vector<ContactLine> out;
  for (const ContactView& c : world.contacts()) {
    if (!(c.state & kClosed) && !c.neck) continue;
    ContactLine line;
    line.contact = c;
    if (bodies.is_disk(c.a.index)) {
      line.kind = ContactKind::disk_disk;
      line.from = world.position(c.a);
      // The image of b the contact's normal points to, x_a + (r_a + r_b + h) n, snapped to b's
      // centre plus a multiple of L_x so that b's coordinates stay exact. (ContactView::point
      // is not used: it is off by L_x when b wrapped across the seam during the last step.)
      const Vec2 image = line.from + (world.radius(c.a) + world.radius(c.b) + c.gap) * c.normal;
      Vec2 xb = world.position(c.b);
      if (ws.periodic_x) xb.x += ws.period_x * std::round((image.x - xb.x) / ws.period_x);
      line.to = xb;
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

void write_particles_vtp(const World& world, const std::string& path) {
  const Bodies& bodies = world.bodies();
  const std::vector<std::uint32_t>& disks = bodies.disks;
  std::vector<long long> slot(bodies.size(), -1);  // body index → row of the point arrays
  for (std::size_t k = 0; k < disks.size(); ++k) slot[disks[k]] = static_cast<long long>(k);
  std::vector<long long> contacts(disks.size(), 0), wall_contacts(disks.size(), 0);
  for (const ContactLine& l : contact_lines(world)) {
    const auto a = static_cast<std::size_t>(slot[l.contact.a.index]);
    const auto b = static_cast<std::size_t>(slot[l.contact.b.index]);
    if (l.kind == ContactKind::disk_disk) {
      ++contacts[a];
      ++contacts[b];
    } else {
      ++wall_contacts[b];
    }
  }
  const std::size_t n = disks.size();
  auto id = [&](std::size_t k) { return BodyId{disks[k]}; };

  std::string out;
  append_header(out, world.time());
  out += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" +
         std::to_string(n) + "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  append_array(out, "Float64", "radius", 1, n,
               [&](std::size_t k, int) { return world.radius(id(k)); });
  append_array(out, "Float64", "angle", 1, n,
               [&](std::size_t k, int) { return world.angle(id(k)); });
  append_array(out, "Float64", "velocity", 3, n,
               [&](std::size_t k, int c) { return component(world.velocity(id(k)), c); });
  append_array(out, "Float64", "angular_velocity", 1, n,
               [&](std::size_t k, int) { return world.angular_velocity(id(k)); });
  append_array(out, "Int32", "contact_count", 1, n,
               [&](std::size_t k, int) { return contacts[k]; });
  append_array(out, "Int32", "wall_contact_count", 1, n,
               [&](std::size_t k, int) { return wall_contacts[k]; });
  append_array(out, "Int32", "id", 1, n,
               [&](std::size_t k, int) { return static_cast<long long>(disks[k]); });
  out += "      </PointData>\n";
  out += "      <CellData>\n      </CellData>\n";
  out += "      <Points>\n";
  append_array(out, "Float64", nullptr, 3, n,
               [&](std::size_t k, int c) { return component(world.position(id(k)), c); });
  out += "      </Points>\n";
  append_cells(out, "Verts", n, 1);
  append_footer(out);
  write_atomically(path, out);
}

void write_contacts_vtp(const World& world, const std::string& path) {
  const std::vector<ContactLine> lines = contact_lines(world);
  const std::size_t n = lines.size();
  auto view = [&](std::size_t k) -> const ContactView& { return lines[k].contact; };

  std::string out;
  append_header(out, world.time());
  out += "    <Piece NumberOfPoints=\"" + std::to_string(2 * n) +
         "\" NumberOfVerts=\"0\" NumberOfLines=\"" + std::to_string(n) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out += "      <PointData>\n      </PointData>\n";
  out += "      <CellData Scalars=\"force_n\">\n";
  append_array(out, "Float64", "force_n", 1, n,
               [&](std::size_t k, int) { return view(k).force_n; });
  append_array(out, "Float64", "force_t", 1, n,
               [&](std::size_t k, int) { return view(k).force_t; });
  append_array(out, "Float64", "torque_r", 1, n,
               [&](std::size_t k, int) { return view(k).torque_r; });
  append_array(out, "Float64", "gap", 1, n, [&](std::size_t k, int) { return view(k).gap; });
  append_array(out, "Int32", "neck", 1, n,
               [&](std::size_t k, int) { return static_cast<long long>(view(k).neck); });
  append_array(out, "Int32", "state", 1, n,
               [&](std::size_t k, int) { return static_cast<long long>(view(k).state); });
  append_array(out, "Int32", "kind", 1, n,
               [&](std::size_t k, int) { return static_cast<long long>(lines[k].kind); });
  append_array(out, "Int32", "body_a", 1, n,
               [&](std::size_t k, int) { return static_cast<long long>(view(k).a.index); });
  append_array(out, "Int32", "body_b", 1, n,
               [&](std::size_t k, int) { return static_cast<long long>(view(k).b.index); });
  out += "      </CellData>\n";
  out += "      <Points>\n";
  append_array(out, "Float64", nullptr, 3, 2 * n, [&](std::size_t p, int c) {
    const ContactLine& l = lines[p / 2];
    return component(p % 2 == 0 ? l.from : l.to, c);
  });
  out += "      </Points>\n";
  append_cells(out, "Lines", n, 2);
  append_footer(out);
  write_atomically(path, out);
}

PvdSeries::PvdSeries(std::string dir, std::string basename)
    : dir_(std::move(dir)), basename_(std::move(basename)) {}

void PvdSeries::add(double time, const std::string& relative_file) {
  entries_.push_back({time, relative_file});
}

std::string PvdSeries::path() const {
  return (std::filesystem::path(dir_) / (basename_ + ".pvd")).string();
}

void PvdSeries::write() const {
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n";
  out += "  <Collection>\n";
  for (const Entry& e : entries_) {
    out += "    <DataSet timestep=\"";
    append_number(out, e.time);
    out += "\" group=\"\" part=\"0\" file=\"";
    append_xml_attribute(out, e.file);
    out += "\"/>\n";
  }
  out += "  </Collection>\n";
  out += "</VTKFile>\n";
  write_atomically(path(), out);
}

}  // namespace compacta
