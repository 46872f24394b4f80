// The files of a run folder (docs/formats.md): series.csv, profiles.csv, levels.csv, the
// ParaView frames under vtk/ with particles.pvd and contacts.pvd, pictures, and atomic writes.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "measure.hpp"
#include "output_vtk.hpp"
#include "output_vtk_3d.hpp"
#include "scenario.hpp"
#include "scenes.hpp"
#include "world.hpp"

namespace compacta {

// Writes `text` to `path` through a temporary file and a rename, so that readers (and a run
// killed at any moment) see either the old or the new complete file.
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

// PNG picture of the state: disks and the force network (render_png.hpp).
void write_picture(const World& world, const scenes::CompactionBox& box,
                   const std::filesystem::path& path);

struct SeriesRow {
  std::uint64_t step = 0;
  Measurement m;
  double applied_stress = 0.0;  // σ on the piston [force/length]
  double stress_scale = 1.0;    // r/F_c: σ̃ = σ · stress_scale
  double piston_work = 0.0;
  double gravity_work = 0.0;
  double dissipated = 0.0;
  double piston_kinetic = 0.0;  // the piston's own book (docs/formats.md, "Energy books")
  double drive_work = 0.0;
  double piston_gravity_work = 0.0;
  double piston_impact_loss = 0.0;
  RunStats run;
  StepStats last;
};

class OutputFiles {
 public:
  OutputFiles() = default;
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;
  ~OutputFiles();

  // Opens the CSV files of `dir`. append: continue files cut back to the given sizes (resume);
  // otherwise create them with their headers.
  void open(const std::filesystem::path& dir, bool append, std::uint64_t series_bytes,
            std::uint64_t profiles_bytes, std::uint64_t levels_bytes);
  void write_series(const SeriesRow& row);
  void write_profile(const World& world, const scenes::CompactionBox& box, int bins);
  void write_level(int level, double sigma_tilde, const Measurement& m, bool at_rest,
                   const Scenario& s);
  // Frame `frame` of the ParaView series; `times` lists the frames written so far (updated).
  void write_vtk(const World& world, const std::filesystem::path& dir, int frame,
                 std::vector<double>& times);
  void flush();
  void sizes(std::uint64_t& series, std::uint64_t& profiles, std::uint64_t& levels) const;

 private:
  void close();
  std::FILE* series_ = nullptr;
  std::FILE* profiles_ = nullptr;
  std::FILE* levels_ = nullptr;
};

// ParaView frame `frame` of a World or World3 state: DIR/vtk/particles_NNNNNN.vtp and
// contacts_NNNNNN.vtp, and the collections DIR/particles.pvd, DIR/contacts.pvd rewritten with
// the frames 0…frame (times[f] the time of frame f; this one's set here).
template <class W>
void write_vtk_frame(const W& world, const std::filesystem::path& dir, int frame,
                     std::vector<double>& times) {
  std::filesystem::create_directories(dir / "vtk");
  char name[64];
  std::snprintf(name, sizeof name, "%06d", frame);
  const std::string particles = std::string("vtk/particles_") + name + ".vtp";
  const std::string contacts = std::string("vtk/contacts_") + name + ".vtp";
  write_particles_vtp(world, (dir / particles).string());
  write_contacts_vtp(world, (dir / contacts).string());
  times.resize(static_cast<std::size_t>(frame) + 1);
  times[static_cast<std::size_t>(frame)] = world.time();
  PvdSeries pp(dir.string(), "particles");
  PvdSeries pc(dir.string(), "contacts");
  for (std::size_t f = 0; f < times.size(); ++f) {
    std::snprintf(name, sizeof name, "%06zu", f);
    pp.add(times[f], std::string("vtk/particles_") + name + ".vtp");
    pc.add(times[f], std::string("vtk/contacts_") + name + ".vtp");
  }
  pp.write();
  pc.write();
}

}  // namespace compacta
