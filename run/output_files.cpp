#include "output_files.hpp"

#include <unistd.h>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "observables.hpp"
#include "output_vtk.hpp"
#include "render_png.hpp"

namespace compacta {

namespace fs = std::filesystem;

void write_text_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(errno));
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() &&
                    std::fflush(f) == 0 && fsync(fileno(f)) == 0;
    std::fclose(f);
    if (!ok) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

void write_picture(const World& world, const scenes::CompactionBox&, const fs::path& path) {
  render_png(world, path.string(), RenderSettings{});
}

namespace {

// series.csv columns: name, unit, meaning (docs/formats.md lists the same).
const char* const kSeriesHeader =
    "time,step,piston_y,piston_vy,sigma_applied,sigma_tilde_applied,sigma_xx,sigma_yy,sigma_xy,"
    "sigma_kinetic_yy,sigma_piston,sigma_tilde_x,sigma_tilde_y,nu,volume_excess,z,"
    "z_no_rattlers,contacts,closed,necks,necks_formed,necks_broken,kinetic_energy,piston_work,"
    "gravity_work,dissipated_energy,sweeps,residual,steps_at_cap,piston_kinetic_energy,drive_work,"
    "piston_gravity_work,piston_impact_loss,law_residual_max,law_residual_mean\n";
const char* const kProfilesHeader = "time,bin,y,nu,vy\n";
const char* const kLevelsHeader =
    "level,sigma_tilde,time,nu,volume_excess,sigma_tilde_x,sigma_tilde_y,sigma_tilde_piston,z,"
    "z_no_rattlers,at_rest\n";

std::FILE* open_csv(const fs::path& path, bool append, std::uint64_t bytes, const char* header) {
  if (append) {
    // Cut back to the size recorded in the checkpoint: rows written after it are written again.
    if (fs::exists(path)) fs::resize_file(path, bytes);
    std::FILE* f = std::fopen(path.c_str(), "ab");
    if (!f) throw std::runtime_error("cannot open " + path.string());
    return f;
  }
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot create " + path.string());
  std::fputs(header, f);
  return f;
}

std::uint64_t position(std::FILE* f) {
  return f ? static_cast<std::uint64_t>(std::ftell(f)) : 0;
}

}  // namespace

OutputFiles::~OutputFiles() {
  close();
}

void OutputFiles::close() {
  for (std::FILE** f : {&series_, &profiles_, &levels_}) {
    if (*f) std::fclose(*f);
    *f = nullptr;
  }
}

void OutputFiles::open(const fs::path& dir, bool append, std::uint64_t series_bytes,
                       std::uint64_t profiles_bytes, std::uint64_t levels_bytes) {
  close();
  series_ = open_csv(dir / "series.csv", append, series_bytes, kSeriesHeader);
  profiles_ = open_csv(dir / "profiles.csv", append, profiles_bytes, kProfilesHeader);
  levels_ = open_csv(dir / "levels.csv", append, levels_bytes, kLevelsHeader);
}

void OutputFiles::write_series(const SeriesRow& r) {
  const Measurement& m = r.m;
  const double k = r.stress_scale;
  std::fprintf(
      series_,
      "%.17g,%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
      "%.17g,%.17g,%.17g,%.17g,%u,%u,%u,%llu,%llu,%.17g,%.17g,%.17g,%.17g,%d,%.6g,%llu,%.17g,"
      "%.17g,%.17g,%.17g,%.6g,%.6g\n",
      m.time, static_cast<unsigned long long>(r.step), m.piston_y, m.piston_vy, r.applied_stress,
      r.applied_stress * k, m.sigma_xx, m.sigma_yy, m.sigma_xy, m.sigma_kinetic_yy, m.sigma_piston,
      m.sigma_xx * k, m.sigma_yy * k, m.nu, m.volume_excess, m.z, m.z_no_rattlers, m.contacts,
      m.closed, m.necks, static_cast<unsigned long long>(r.run.necks_formed),
      static_cast<unsigned long long>(r.run.necks_broken), m.kinetic_energy, r.piston_work,
      r.gravity_work, r.dissipated, r.last.sweeps, r.last.residual,
      static_cast<unsigned long long>(r.run.steps_at_cap), r.piston_kinetic, r.drive_work,
      r.piston_gravity_work, r.piston_impact_loss, r.last.law_residual_max,
      r.last.law_residual_mean);
}

void OutputFiles::write_profile(const World& world, const scenes::CompactionBox& box, int bins) {
  const Profiles p = profiles(world, box, bins);
  for (std::size_t b = 0; b < p.y.size(); ++b) {
    std::fprintf(profiles_, "%.17g,%zu,%.17g,%.17g,%.17g\n", world.time(), b, p.y[b],
                 p.solid_fraction[b], p.velocity_y[b]);
  }
}

void OutputFiles::write_level(int level, double sigma_tilde, const Measurement& m, bool at_rest,
                              const Scenario& s) {
  std::fprintf(levels_, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", level,
               sigma_tilde, m.time, m.nu, m.volume_excess, sigma_tilde_of(s, m.sigma_xx),
               sigma_tilde_of(s, m.sigma_yy), sigma_tilde_of(s, m.sigma_piston), m.z,
               m.z_no_rattlers, at_rest ? 1 : 0);
  std::fflush(levels_);
}

void OutputFiles::write_vtk(const World& world, const fs::path& dir, int frame,
                            std::vector<double>& times) {
  write_vtk_frame(world, dir, frame, times);
}

void OutputFiles::flush() {
  for (std::FILE* f : {series_, profiles_, levels_}) {
    if (f) std::fflush(f);
  }
}

void OutputFiles::sizes(std::uint64_t& series, std::uint64_t& profiles,
                        std::uint64_t& levels) const {
  series = position(series_);
  profiles = position(profiles_);
  levels = position(levels_);
}

}  // namespace compacta
