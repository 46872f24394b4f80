// ParaView output of a World state: VTK XML PolyData files (.vtp) for the disks and the contact
// network, and a .pvd collection that lists them by time. All files are ASCII VTK XML 1.0 with
// full double precision (shortest round-trip decimal), written to `path.tmp` and renamed onto
// `path`, so a run interrupted while writing leaves the previous complete file.
// Every array, its unit and meaning: docs/formats-vtk-png.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "world.hpp"

namespace compacta {

enum class ContactKind : std::uint8_t { disk_disk = 0, disk_wall = 1, disk_piston = 2 };

// A contact of the force network as both outputs draw it.
struct ContactLine {
  ContactView contact;
  ContactKind kind = ContactKind::disk_disk;
  Vec2 from{};  // centre of disk a; for a wall or piston contact the centre of the disk (b)
  // disk–disk: centre of the periodic image of b the contact refers to, x_a + (r_a + r_b + h) n
  // snapped to b's centre plus an exact multiple of L_x; wall or piston: the contact point
  // (ContactView::point, mid-gap).
  Vec2 to{};
};

// The contacts of the last step that are closed (ContactState kClosed) or carry a neck, in the
// engine's contact order. Open pairs without a neck carry no force and are left out.
std::vector<ContactLine> contact_lines(const World& world);

// One vertex per disk at (x, y, 0), in body order. Point data:
//   radius [length], angle [rad], velocity (v_x, v_y, 0) [length/time],
//   angular_velocity ω [1/time], contact_count (disk–disk contacts that are closed or carry a
//   neck: the coordination number), wall_contact_count (same for walls and the piston),
//   id (body index, BodyId::index).
void write_particles_vtp(const World& world, const std::string& path);

// One line per contact of the last step that is closed or carries a neck. A disk–disk line runs
// from the centre of a to the centre of the periodic image of b nearest to a (a line never spans
// the box); a wall or piston contact runs from the disk centre to the contact point on the wall.
// Cell data: force_n R_n (compressive > 0) [force], force_t R_t along t = ẑ × n [force],
// torque_r T_r [force·length] (all acting on b), gap h [length], neck (0/1), state
// (ContactState bits), kind (0 disk–disk, 1 disk–wall, 2 disk–piston), body_a, body_b (indices).
void write_contacts_vtp(const World& world, const std::string& path);

// A ParaView collection (.pvd) of one time series: dir/basename.pvd lists (time, file) entries
// in the order added; files are given relative to dir. A run keeps one series for particles and
// one for contacts (two .pvd files opened side by side in ParaView).
class PvdSeries {
 public:
  PvdSeries(std::string dir, std::string basename);

  void add(double time, const std::string& relative_file);
  // Rewrites the whole .pvd atomically (tmp file, then rename); call it after each add so that
  // an interrupted run leaves a valid collection of the files written so far.
  void write() const;

  std::string path() const;  // dir/basename.pvd
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    double time;
    std::string file;
  };
  std::string dir_;
  std::string basename_;
  std::vector<Entry> entries_;
};

}  // namespace compacta
