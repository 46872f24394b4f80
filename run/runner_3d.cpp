#include "runner_3d.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "constants.hpp"
#include "observables_3d.hpp"
#include "output_files.hpp"
#include "output_schedule.hpp"
#include "packing_csv.hpp"
#include "packing_setup.hpp"
#include "packings_3d.hpp"
#include "render_png_3d.hpp"
#include "rest_rule.hpp"
#include "run_folder.hpp"
#include "scenario_io.hpp"
#include "version.hpp"
#include "world_3d.hpp"

namespace compacta {

namespace fs = std::filesystem;

double ballistic_period_3d(const Scenario& s) {
  if (!(s.box.aspect_ratio > 0.0)) return s.box.period_x;
  const auto& p = s.packing;
  const double volume = p.count * 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius, 3);
  return std::cbrt(volume / (kBallisticSolidFraction3D * s.box.aspect_ratio));
}

namespace {

// The narrowest periodic box, 4 (2 r_max + a) with a = solver.alert_distance × r, as in 2D
// (docs/formats.md): a pair then never reaches two images.
double min_period_3d(const Scenario& s, double r_max) {
  return 4.0 * (2.0 * r_max + s.solver_alert_distance * s.packing.radius);
}

// What a 3D run refuses before it makes a folder (the parser checked each key's range).
std::string refusal_3d(const Scenario& s) {
  if (s.packing.kind == PackingKind::fractal) {
    return "dimension = 3: packing.kind = \"fractal\" is not implemented in 3D (ballistic or file)";
  }
  if (s.solver.acceleration != SolverAcceleration::none) {
    return "dimension = 3: only solver.acceleration = \"none\" is implemented";
  }
  const double r = s.packing.radius;
  const double reach = 2.0 * (2.0 * r + s.solver_alert_distance * r);
  if (ballistic_period_3d(s) < 2.0 * reach) {
    return "dimension = 3: L_x = L_z must exceed 4 (2 r + alert) (box.period_x or "
           "box.aspect_ratio)";
  }
  return "";
}

// σ̃ of quasi-static level k: geometric steps from stress_start to stress_end (as in 2D).
double level_stress_tilde(const Scenario& s, int level) {
  const auto& p = s.protocol;
  if (p.levels <= 1) return p.stress_start;
  const double f = static_cast<double>(level) / (p.levels - 1);
  return p.stress_start * std::pow(p.stress_end / p.stress_start, f);
}

class Run3 {
 public:
  Run3(const Scenario& s, const RunOptions& o) : s_(s), o_(o), dir_(o.out_dir) {
    apply_3d_solver_default(s_);  // a scenario built in code (Python) has no file to read
  }
  int start();

 private:
  void place(const Packing3& packing);
  void set_stress(double sigma_tilde);
  bool step_protocol();  // false once the protocol has ended
  std::string divergence() const;
  void write_series_row();
  void write_level(bool at_rest);
  void write_packing(const fs::path& path) const;
  void write_vtk() { write_vtk_frame(*world_, dir_, vtk_frames_++, vtk_times_); }
  void write_picture(const std::string& name) const {
    if (s_.output.png) render_png(*world_, (dir_ / name).string());
  }
  void write_summary(const char* status) const;
  double area() const { return world_->box().period_x * world_->box().period_z; }
  double load() const { return applied_ + s_.gravity * world_->mass(box_.piston) / area(); }

  Scenario s_;
  RunOptions o_;
  fs::path dir_;
  FolderLock lock_;
  std::unique_ptr<World3> world_;
  CompactionBox3 box_;
  double applied_ = 0.0;  // σ on the piston [force/length²]
  double nu_max_ = 0.0;
  Measurement3 initial_{};
  RestState rest_{};
  std::uint64_t step_ = 0, level_start_ = 0;
  int level_ = 0;
  int finished_ = 0;  // 1 at rest / target reached, 2 time limit
  int vtk_frames_ = 0;
  std::vector<double> vtk_times_;
  std::FILE* series_ = nullptr;
  std::FILE* levels_ = nullptr;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

void Run3::place(const Packing3& packing) {
  double top = 0.0, mass = 0.0;
  for (std::size_t k = 0; k < packing.centres.size(); ++k) {
    const double r = packing.radii[k];
    box_.spheres.push_back(world_->add_sphere(
        {.position = packing.centres[k], .radius = r, .density = s_.packing.density}));
    mass += world_->mass(box_.spheres.back());
    top = std::max(top, packing.centres[k].y + r);
  }
  box_.floor = world_->add_plane({.point = {}, .normal = {0.0, 1.0, 0.0}, .material = s_.floor});
  const double piston_mass = s_.piston.mass > 0.0 ? s_.piston.mass : s_.piston.mass_ratio * mass;
  box_.piston = world_->add_piston({.y = top,
                                    .mass = piston_mass,
                                    .drive = PistonDrive::force,
                                    .force = 0.0,
                                    .feels_gravity = true,
                                    .material = s_.piston_material});
  world_->form_necks(0.5 * s_.particles.cohesion_range);
}

void Run3::set_stress(double sigma_tilde) {
  applied_ = sigma_of(s_, sigma_tilde);
  world_->set_piston_force(box_.piston, applied_ * area());
}

int Run3::start() {
  const std::string why = refusal_3d(s_);
  if (!why.empty()) {
    std::fprintf(stderr, "%s: %s\n", s_.source_file.c_str(), why.c_str());
    return kRunBadInput;
  }
  Packing3 packing;
  if (s_.packing.kind == PackingKind::file) {
    try {
      packing = read_packing_csv_3d(fs::path(s_.source_dir) / s_.packing.file);
    } catch (const PackingFileError& e) {
      std::fprintf(stderr, "%s: packing.file: %s\n", s_.source_file.c_str(), e.what());
      return kRunBadInput;
    }
    // The resolved scenario names the file by its absolute path (as in 2D).
    s_.packing.file =
        fs::absolute(fs::path(s_.source_dir) / s_.packing.file).lexically_normal().string();
  } else {
    const double period = ballistic_period_3d(s_);
    packing = ballistic_deposit_3d({.count = s_.packing.count,
                                    .radius = s_.packing.radius,
                                    .period_x = period,
                                    .period_z = period,
                                    .capture_distance = s_.packing.capture_distance,
                                    .seed = s_.seed});
  }
  double r_max = 0.0;
  for (const double r : packing.radii) r_max = std::max(r_max, r);
  if (std::min(packing.period_x, packing.period_z) < min_period_3d(s_, r_max)) {
    std::fprintf(stderr, "%s: dimension = 3: L_x and L_z must exceed 4 (2 r_max + alert)\n",
                 s_.source_file.c_str());
    return kRunBadInput;
  }
  if (!open_fresh_folder(dir_, lock_)) return kRunBadInput;
  write_text_atomically(dir_ / "scenario.toml", write_scenario(s_));
  world_ = std::make_unique<World3>(world_settings(s_, packing.period_x), packing.period_z);
  place(packing);
  nu_max_ = s_.analysis.nu_max;
  const auto& p = s_.protocol;
  switch (p.kind) {
    case ProtocolKind::shock:
    case ProtocolKind::vmin:
      set_stress(p.stress);
      break;
    case ProtocolKind::strain:
      world_->set_piston_velocity(box_.piston, -p.velocity);
      break;
    case ProtocolKind::quasistatic:
      set_stress(level_stress_tilde(s_, 0));
      break;
  }
  initial_ = measure(*world_, box_, nu_max_);
  series_ = std::fopen((dir_ / "series.csv").c_str(), "w");
  if (series_ == nullptr) throw std::runtime_error("cannot write series.csv");
  std::fprintf(series_,
               "time,step,piston_y,piston_vy,sigma_applied,sigma_tilde_applied,sigma_xx,sigma_yy,"
               "sigma_zz,sigma_xy,sigma_xz,sigma_yz,sigma_piston,sigma_tilde_x,sigma_tilde_y,"
               "sigma_tilde_z,nu,volume_excess,z,z_no_rattlers,contacts,closed,necks,"
               "kinetic_energy,sweeps,residual,steps_at_cap,law_residual_max,law_residual_mean\n");
  if (p.kind == ProtocolKind::quasistatic) {
    levels_ = std::fopen((dir_ / "levels.csv").c_str(), "w");
    if (levels_ == nullptr) throw std::runtime_error("cannot write levels.csv");
    std::fprintf(levels_,
                 "level,sigma_tilde,time,nu,volume_excess,sigma_tilde_x,sigma_tilde_y,"
                 "sigma_tilde_z,z,z_no_rattlers,at_rest\n");
  }
  write_series_row();
  write_packing(dir_ / "initial_packing.csv");
  write_vtk();
  write_picture("initial.png");
  if (!o_.quiet) {
    std::printf(
        "compacta %s: %zu spheres (3D), L_x = %g, L_z = %g, initial solid fraction %.4f, "
        "z = %.3f\n",
        version(), box_.spheres.size(), packing.period_x, packing.period_z, initial_.nu,
        initial_.z);
  }
  const OutputSchedule every(s_);
  bool running = true;
  while (running) {
    try {
      world_->step();
    } catch (const std::runtime_error& e) {
      std::fprintf(stderr, "compacta: the engine stopped at step %llu: %s\n",
                   static_cast<unsigned long long>(step_), e.what());
      write_summary("diverged");
      return kRunDiverged;
    }
    ++step_;
    const std::string bad = divergence();
    if (!bad.empty()) {
      std::fprintf(stderr, "compacta: the run diverged at step %llu (t = %g): %s\n",
                   static_cast<unsigned long long>(step_), world_->time(), bad.c_str());
      std::fflush(series_);
      write_summary("diverged");
      return kRunDiverged;
    }
    running = step_protocol();
    if (OutputSchedule::due(every.series, step_)) write_series_row();
    if (OutputSchedule::due(every.vtk, step_)) write_vtk();
    if (OutputSchedule::due(every.png, step_)) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%09llu.png", static_cast<unsigned long long>(step_));
      fs::create_directories(dir_ / "pictures");
      write_picture((fs::path("pictures") / name).string());
    }
    if (o_.abort_after_steps >= 0 && step_ >= static_cast<std::uint64_t>(o_.abort_after_steps)) {
      std::fclose(series_);
      return kRunAborted;
    }
  }
  if (!OutputSchedule::due(every.series, step_)) write_series_row();
  if (!OutputSchedule::due(every.vtk, step_)) write_vtk();
  write_picture("final.png");
  std::fclose(series_);
  if (levels_ != nullptr) std::fclose(levels_);
  write_packing(dir_ / "final_packing.csv");
  write_summary(finished_ == 1 ? "finished" : "time_limit");
  if (!o_.quiet) {
    const Measurement3 m = measure(*world_, box_, nu_max_);
    std::printf("%s at t = %g after %llu steps: nu = %.4f, z = %.3f\n",
                finished_ == 1 ? "finished" : "time limit", world_->time(),
                static_cast<unsigned long long>(step_), m.nu, m.z);
  }
  return kRunOk;
}

// NaN or a blow-up: non-finite state, or a sphere far outside the box (docs/formats.md).
std::string Run3::divergence() const {
  const double piston_y = world_->position(box_.piston).y;
  if (!std::isfinite(piston_y)) return "non-finite piston position";
  for (const BodyId b : box_.spheres) {
    const Vec3 x = world_->position(b);
    const Vec3 v = world_->velocity(b);
    if (!std::isfinite(x.x + x.y + x.z + v.x + v.y + v.z)) return "non-finite sphere state";
    if (x.y < -10.0 * world_->radius(b)) return "a sphere fell through the floor";
  }
  return "";
}

bool Run3::step_protocol() {
  const auto& p = s_.protocol;
  const double n = static_cast<double>(box_.spheres.size());
  const RestSample sample{.piston_y = world_->position(box_.piston).y,
                          .piston_vy = world_->velocity(box_.piston).y,
                          .kinetic = packing_kinetic_energy(*world_, box_) / n,
                          .piston_stress = piston_contact_stress(*world_, box_),
                          .converged = world_->last_step().converged};
  const bool at_rest = rest_after_step(p.rest_rule, rest_bounds(s_, load()), sample, rest_);
  const bool out_of_time = static_cast<double>(step_ - level_start_) * s_.time_step >= p.max_time;
  switch (p.kind) {
    case ProtocolKind::shock:
    case ProtocolKind::vmin:
      if (!(at_rest || out_of_time)) return true;
      finished_ = at_rest ? 1 : 2;
      if (p.kind == ProtocolKind::vmin) nu_max_ = solid_fraction(*world_, box_);
      return false;
    case ProtocolKind::strain: {
      const double sigma_tilde_y = sigma_tilde_of(s_, sample.piston_stress);
      if (solid_fraction(*world_, box_) < p.final_solid_fraction && sigma_tilde_y < p.max_stress &&
          !out_of_time) {
        return true;
      }
      finished_ = out_of_time ? 2 : 1;
      return false;
    }
    case ProtocolKind::quasistatic:
      if (!(at_rest || out_of_time)) return true;
      write_level(at_rest);
      if (++level_ >= p.levels) {
        finished_ = 1;
        return false;
      }
      level_start_ = step_;
      rest_ = {};
      set_stress(level_stress_tilde(s_, level_));
      return true;
  }
  return false;
}

void Run3::write_series_row() {
  const Measurement3 m = measure(*world_, box_, nu_max_);
  const StepStats& st = world_->last_step();
  const auto& g = m.sigma.s;
  const double k = stress_scale(s_);
  std::fprintf(series_,
               "%.17g,%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
               "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%u,%u,%u,%.17g,%d,%.6g,%llu,%.6g,%.6g\n",
               m.time, static_cast<unsigned long long>(step_), m.piston_y, m.piston_vy, applied_,
               applied_ * k, g[0][0], g[1][1], g[2][2], g[0][1], g[0][2], g[1][2], m.sigma_piston,
               g[0][0] * k, g[1][1] * k, g[2][2] * k, m.nu, m.volume_excess, m.z, m.z_no_rattlers,
               m.contacts, m.closed, m.necks, m.kinetic_energy, st.sweeps, st.residual,
               static_cast<unsigned long long>(world_->run_stats().steps_at_cap),
               st.law_residual_max, st.law_residual_mean);
}

void Run3::write_level(bool at_rest) {
  const Measurement3 m = measure(*world_, box_, nu_max_);
  const double k = stress_scale(s_);
  std::fprintf(levels_, "%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", level_,
               level_stress_tilde(s_, level_), m.time, m.nu, m.volume_excess, m.sigma.s[0][0] * k,
               m.sigma.s[1][1] * k, m.sigma.s[2][2] * k, m.z, m.z_no_rattlers, at_rest ? 1 : 0);
  std::fflush(levels_);
}

// The spheres as a packing file (packing_csv.hpp): packing.kind = "file" starts a run from it.
void Run3::write_packing(const fs::path& path) const {
  Packing3 p;
  p.period_x = world_->box().period_x;
  p.period_z = world_->box().period_z;
  for (const BodyId b : box_.spheres) {
    p.centres.push_back(world_->position(b));
    p.radii.push_back(world_->radius(b));
  }
  write_packing_csv(p, path);
}

void Run3::write_summary(const char* status) const {
  using nlohmann::json;
  const double k = stress_scale(s_);
  const auto state = [&](const Measurement3& m) {
    return json{{"nu", m.nu},
                {"volume_excess", m.volume_excess},
                {"z", m.z},
                {"z_no_rattlers", m.z_no_rattlers},
                {"necks", m.necks},
                {"sigma_x", m.sigma.s[0][0]},
                {"sigma_y", m.sigma.s[1][1]},
                {"sigma_z", m.sigma.s[2][2]},
                {"sigma_tilde_x", m.sigma.s[0][0] * k},
                {"sigma_tilde_y", m.sigma.s[1][1] * k},
                {"sigma_tilde_z", m.sigma.s[2][2] * k},
                {"sigma_tilde_piston", m.sigma_piston * k},
                {"kinetic_energy", m.kinetic_energy}};
  };
  const RunStats& r = world_->run_stats();
  json j;
  j["compacta_version"] = version();
  j["dimension"] = 3;
  j["status"] = status;
  j["protocol"] = scenario_value(s_, "protocol.kind");
  j["particles"] = box_.spheres.size();
  j["period_x"] = world_->box().period_x;
  j["period_z"] = world_->box().period_z;
  j["steps"] = r.steps;
  j["time"] = world_->time();
  j["steps_at_sweep_cap"] = r.steps_at_cap;
  j["mean_sweeps"] =
      r.steps > 0 ? static_cast<double>(r.sweeps) / static_cast<double>(r.steps) : 0.0;
  j["max_sweeps_in_a_step"] = r.max_sweeps_in_a_step;
  j["law_residual"] = {
      {"max", r.max_law_residual},
      {"mean", r.steps > 0 ? r.sum_law_residual_mean / static_cast<double>(r.steps) : 0.0}};
  j["at_rest"] = finished_ == 1;
  j["sigma_applied"] = applied_;
  j["sigma_tilde_applied"] = applied_ * k;
  j["nu_max"] = nu_max_;
  j["initial"] = state(initial_);
  j["final"] = state(measure(*world_, box_, nu_max_));
  if (s_.protocol.kind == ProtocolKind::quasistatic) j["levels_file"] = "levels.csv";
  j["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  write_text_atomically(dir_ / "summary.json", j.dump(2) + "\n");
}

}  // namespace

int run_scenario_3d(const Scenario& s, const RunOptions& options) {
  Run3 run(s, options);
  return run.start();
}

}  // namespace compacta
