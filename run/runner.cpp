#include "runner.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "checkpoint.hpp"
#include "divergence.hpp"
#include "energy_books.hpp"
#include "measure.hpp"
#include "output_files.hpp"
#include "packing_csv.hpp"
#include "packing_setup.hpp"
#include "protocol.hpp"
#include "run_folder.hpp"
#include "run_state.hpp"
#include "scenario_io.hpp"
#include "setup_check.hpp"
#include "version.hpp"

namespace compacta {

namespace fs = std::filesystem;

namespace {

std::uint64_t steps_for(double interval, double dt) {
  if (interval <= 0.0) return 0;
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(interval / dt)));
}

class Run {
 public:
  Run(const Scenario& s, const RunOptions& o) : s_(s), o_(o), dir_(o.out_dir) {}

  int start_fresh();
  int resume();

 private:
  int begin();  // from the resolved scenario: packing, first outputs, first checkpoint, loop
  int loop();
  const char* finished_status() const { return st_.finished == 1 ? "finished" : "time_limit"; }
  void write_series_row();
  void write_profile();
  void write_vtk_frame();
  void write_frame_picture();
  // The disks as a packing file (packing.kind = "file" starts a run from it).
  void write_packing(const fs::path& path) const;
  void write_checkpoint();
  void read_checkpoint();
  void write_summary(const char* status);
  RunStep step_report(bool last) const {
    return {.step = st_.step,
            .time = world_->time(),
            .floor = st_.floor,
            .piston = st_.piston,
            .sigma_tilde_applied = sigma_tilde_of(s_, st_.applied_stress),
            .level = st_.level,
            .last = last};
  }
  void log_progress(bool force);
  void open_outputs(bool append);
  void flush_outputs();

  Scenario s_;
  RunOptions o_;
  fs::path dir_;
  std::unique_ptr<World> world_;
  scenes::CompactionBox box_;
  RunState st_;
  std::vector<double> vtk_times_;
  double nu_max_ = 0.0;
  OutputFiles files_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_log_ = started_;
  std::uint64_t steps_this_session_ = 0;
  FolderLock lock_;
  std::optional<Packing> packing_;  // the initial packing, once check_setup has built it
};

int Run::start_fresh() {
  // Every check of the setup first (packing files read, packing built): a refused scenario
  // creates no folder.
  Packing packing;
  const std::vector<ScenarioIssue> issues = check_setup(s_, &packing);
  if (!issues.empty()) {
    std::fprintf(stderr, "%s\n", ScenarioError(issues).what());
    return kRunBadInput;
  }
  packing_ = std::move(packing);
  if (fs::exists(dir_) && !fs::is_directory(dir_)) {
    std::fprintf(stderr, "%s: --out names a file, not a folder\n", dir_.c_str());
    return kRunBadInput;
  }
  fs::create_directories(dir_);
  std::string why;
  if (!lock_.acquire(dir_, why)) {
    std::fprintf(stderr, "%s: %s\n", dir_.c_str(), why.c_str());
    return kRunBadInput;
  }
  if (!holds_no_run(dir_)) {
    std::fprintf(stderr,
                 "%s: output folder exists and is not empty; choose another --out or continue "
                 "it with --resume\n",
                 dir_.c_str());
    return kRunBadInput;
  }
  if (s_.packing.kind == PackingKind::file) {
    // The resolved scenario names the packing by its absolute path, so that it reads back
    // from the run folder (--resume) as from anywhere else.
    s_.packing.file =
        fs::absolute(fs::path(s_.source_dir) / s_.packing.file).lexically_normal().string();
  }
  write_text_atomically(dir_ / "scenario.toml", write_scenario(s_));
  return begin();
}

int Run::begin() {
  const Packing packing = packing_ ? std::move(*packing_) : make_initial_packing(s_);
  packing_.reset();
  world_ = std::make_unique<World>(world_settings(s_, packing.period_x));
  box_ = place_packing(*world_, s_, packing);
  st_.floor = box_.floor.index;
  st_.piston = box_.piston.index;
  st_.period_x = packing.period_x;
  nu_max_ = s_.analysis.nu_max;
  begin_protocol(*world_, s_, st_);
  const Measurement m = measure(*world_, box_, nu_max_);
  st_.initial_kinetic = m.kinetic_energy;
  st_.initial_piston_kinetic = piston_kinetic_energy(*world_, box_);
  st_.initial_nu = m.nu;
  st_.initial_z = m.z;
  open_outputs(false);
  write_series_row();
  if (s_.output.profile_interval > 0) write_profile();
  write_vtk_frame();
  if (s_.output.png) write_picture(*world_, box_, dir_ / "initial.png");
  write_packing(dir_ / "initial_packing.csv");
  write_checkpoint();  // a run killed before its first periodic checkpoint can still resume
  if (!o_.quiet) {
    std::printf("compacta %s: %zu disks, L_x = %g, initial solid fraction %.4f, z = %.3f\n",
                version(), box_.disks.size(), world_->settings().period_x, m.nu, m.z);
  }
  return loop();
}

int Run::resume() {
  if (!fs::is_directory(dir_)) {
    std::fprintf(stderr, "%s: no such run folder\n", dir_.c_str());
    return kRunBadInput;
  }
  std::string why;
  if (!lock_.acquire(dir_, why)) {
    std::fprintf(stderr, "%s: %s\n", dir_.c_str(), why.c_str());
    return kRunBadInput;
  }
  const fs::path scenario = dir_ / "scenario.toml";
  if (!fs::exists(scenario)) {
    if (holds_no_run(dir_)) {
      std::fprintf(stderr,
                   "%s: the run was stopped before it wrote scenario.toml, there is nothing to "
                   "resume; start it again with `compacta run SCENARIO --out %s` (the folder "
                   "counts as empty)\n",
                   dir_.c_str(), dir_.c_str());
    } else {
      std::fprintf(stderr, "%s: no scenario.toml: not a compacta run folder\n", dir_.c_str());
    }
    return kRunBadInput;
  }
  s_ = read_scenario(scenario.string());
  if (!fs::exists(dir_ / "checkpoint.bin")) {
    // Stopped before its first checkpoint (while the initial outputs were written): nothing
    // of the run is lost, it starts again from its resolved scenario, to the same bits.
    if (!o_.quiet) {
      std::printf("%s: no checkpoint yet, starting again from scenario.toml\n", dir_.c_str());
    }
    return begin();
  }
  try {
    read_checkpoint();
  } catch (const CheckpointError& e) {
    std::fprintf(stderr,
                 "%s: cannot resume: %s\n(the folder is left as it is; start the run again "
                 "in a new folder)\n",
                 dir_.c_str(), e.what());
    return kRunBadInput;
  }
  if (st_.finished) {
    // summary.json is written before the finished checkpoint; a folder without it (another
    // version's order) gets it from the final state.
    if (!fs::exists(dir_ / "summary.json")) write_summary(finished_status());
    std::fprintf(stderr, "%s: this run has already finished\n", dir_.c_str());
    return kRunOk;
  }
  open_outputs(true);
  if (!o_.quiet) {
    std::printf("resuming %s at step %llu (t = %g)\n", dir_.c_str(),
                static_cast<unsigned long long>(st_.step), world_->time());
  }
  return loop();
}

int Run::loop() {
  const std::uint64_t series_every = steps_for(s_.output.series_interval, s_.time_step);
  const std::uint64_t profile_every = steps_for(s_.output.profile_interval, s_.time_step);
  const std::uint64_t vtk_every = steps_for(s_.output.vtk_interval, s_.time_step);
  const std::uint64_t png_every = steps_for(s_.output.png_interval, s_.time_step);
  const auto checkpoint_every = static_cast<std::uint64_t>(s_.output.checkpoint_steps);
  bool running = true;
  while (running) {
    const PistonBefore before = piston_before(*world_, box_);
    if (o_.fault_at_step >= 0 && st_.step == static_cast<std::uint64_t>(o_.fault_at_step)) {
      const BodyId d = box_.disks.front();
      world_->set_velocity(d, {o_.fault_velocity, 0.0}, 0.0);  // test hook: a blow-up
    }
    std::string why;
    try {
      world_->step();
      ++st_.step;
      ++steps_this_session_;
      book_step(*world_, box_, s_, before, st_);
      why = divergence(*world_, box_, s_, st_);
    } catch (const std::runtime_error& e) {
      // The engine refuses a state it cannot step (a periodic box narrower than what a body
      // crosses in one step): a blow-up like any other.
      why = std::string("the engine stopped: ") + e.what();
    }
    if (!why.empty()) {
      flush_outputs();
      std::fprintf(stderr,
                   "compacta: the run diverged at step %llu (t = %g): %s\nthe last good "
                   "checkpoint is kept in %s\n",
                   static_cast<unsigned long long>(st_.step), world_->time(), why.c_str(),
                   (dir_ / "checkpoint.bin").c_str());
      write_summary("diverged");
      return kRunDiverged;
    }
    running = step_protocol(*world_, box_, s_, st_, nu_max_, files_);
    if (series_every && st_.step % series_every == 0) write_series_row();
    if (profile_every && st_.step % profile_every == 0) write_profile();
    if (vtk_every && st_.step % vtk_every == 0) write_vtk_frame();
    if (png_every && st_.step % png_every == 0) write_frame_picture();
    if (running && checkpoint_every && st_.step % checkpoint_every == 0) write_checkpoint();
    log_progress(false);
    if (o_.on_step && !o_.on_step(*world_, step_report(!running))) {
      flush_outputs();
      return kRunAborted;
    }
    if (o_.abort_after_steps >= 0 &&
        steps_this_session_ >= static_cast<std::uint64_t>(o_.abort_after_steps)) {
      return kRunAborted;  // as if killed: no final outputs, files as they are
    }
  }
  if (series_every == 0 || st_.step % series_every != 0) write_series_row();
  if (vtk_every == 0 || st_.step % vtk_every != 0) write_vtk_frame();
  if (s_.output.png) write_picture(*world_, box_, dir_ / "final.png");
  write_packing(dir_ / "final_packing.csv");
  log_progress(true);
  // summary.json first: a checkpoint that says "finished" implies the summary exists (killed
  // between the two, --resume runs the end again from the last periodic checkpoint).
  write_summary(finished_status());
  write_checkpoint();  // the finished state, so --resume says it is done
  return kRunOk;
}

void Run::open_outputs(bool append) {
  files_.open(dir_, append, st_.series_bytes, st_.profiles_bytes, st_.levels_bytes);
}

void Run::flush_outputs() {
  files_.flush();
}

void Run::write_series_row() {
  const Measurement m = measure(*world_, box_, nu_max_);
  SeriesRow row;
  row.step = st_.step;
  row.m = m;
  row.applied_stress = st_.applied_stress;
  row.stress_scale = stress_scale(s_);
  row.piston_work = st_.piston_work;
  row.gravity_work = st_.gravity_work;
  row.dissipated = dissipated_energy(st_, m.kinetic_energy);
  row.piston_kinetic = piston_kinetic_energy(*world_, box_);
  row.drive_work = st_.drive_work;
  row.piston_gravity_work = st_.piston_gravity_work;
  row.piston_impact_loss = st_.piston_impact_loss;
  row.run = world_->run_stats();
  row.last = world_->last_step();
  files_.write_series(row);
}

void Run::write_profile() {
  files_.write_profile(*world_, box_, s_.output.profile_bins);
}

void Run::write_vtk_frame() {
  files_.write_vtk(*world_, dir_, st_.vtk_frames, vtk_times_);
  ++st_.vtk_frames;
}

void Run::write_frame_picture() {
  fs::create_directories(dir_ / "pictures");
  char name[64];
  std::snprintf(name, sizeof name, "frame_%09llu.png", static_cast<unsigned long long>(st_.step));
  write_picture(*world_, box_, dir_ / "pictures" / name);
}

void Run::write_packing(const fs::path& path) const {
  Packing p;
  p.period_x = world_->settings().period_x;
  for (const BodyId d : box_.disks) {
    p.centres.push_back(world_->position(d));
    p.radii.push_back(world_->radius(d));
  }
  write_packing_csv(p, path);
}

void Run::write_checkpoint() {
  flush_outputs();
  files_.sizes(st_.series_bytes, st_.profiles_bytes, st_.levels_bytes);
  st_.wall_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  started_ = std::chrono::steady_clock::now();
  Checkpoint c;
  c.scenario_hash = fnv1a(write_scenario(s_));
  c.run = st_;
  c.nu_max = nu_max_;
  c.vtk_times = vtk_times_;
  std::ostringstream world(std::ios::binary);
  world_->write_state(world);
  c.world_state = world.str();
  write_text_atomically(dir_ / "checkpoint.bin", encode_checkpoint(c));
}

void Run::read_checkpoint() {
  const fs::path path = dir_ / "checkpoint.bin";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path.string() + ": cannot open");
  const std::string bytes{std::istreambuf_iterator<char>(in), {}};
  const Checkpoint c = decode_checkpoint(bytes);
  if (c.scenario_hash != fnv1a(write_scenario(s_))) {
    throw CheckpointError(
        "scenario.toml is not the scenario this checkpoint was written with (edited or "
        "corrupt)");
  }
  // A World with the scenario's settings, then its complete state from the checkpoint.
  auto world = std::make_unique<World>(world_settings(s_, c.run.period_x));
  restore_world(c, *world);
  // The CSV files are cut back to the recorded sizes: they must be at least that long.
  const std::pair<const char*, std::uint64_t> files[] = {{"series.csv", c.run.series_bytes},
                                                         {"profiles.csv", c.run.profiles_bytes},
                                                         {"levels.csv", c.run.levels_bytes}};
  for (const auto& [name, bytes_recorded] : files) {
    std::error_code ec;
    const auto size = fs::file_size(dir_ / name, ec);
    if (ec || size < bytes_recorded) {
      throw CheckpointError(std::string(name) + " is missing or shorter than the checkpoint " +
                            "records (" + std::to_string(bytes_recorded) + " bytes)");
    }
  }
  st_ = c.run;
  nu_max_ = c.nu_max;
  vtk_times_ = c.vtk_times;
  world_ = std::move(world);
  box_.floor = {st_.floor};
  box_.piston = {st_.piston};
  box_.disks.clear();
  for (const auto d : world_->bodies().disks) box_.disks.push_back({d});
}

void Run::write_summary(const char* status) {
  const Measurement m = measure(*world_, box_, nu_max_);
  const double load = piston_load(*world_, box_, s_, st_);
  const RunStats& r = world_->run_stats();
  nlohmann::ordered_json j;
  j["compacta_version"] = version();
  j["status"] = status;
  j["at_rest"] = st_.finished == 1;
  j["protocol"] = scenario_value(s_, "protocol.kind");
  j["particles"] = box_.disks.size();
  j["period_x"] = world_->settings().period_x;
  j["time"] = world_->time();
  j["steps"] = r.steps;
  j["steps_at_sweep_cap"] = r.steps_at_cap;
  j["mean_sweeps"] = r.steps ? static_cast<double>(r.sweeps) / static_cast<double>(r.steps) : 0.0;
  j["max_sweeps_in_a_step"] = r.max_sweeps_in_a_step;
  // The contact-law residual relative to the mean force (docs/physics.md M11b).
  j["law_residual"] = {
      {"max", r.max_law_residual},
      {"mean", r.steps ? r.sum_law_residual_mean / static_cast<double>(r.steps) : 0.0}};
  j["wall_time_s"] =
      st_.wall_seconds +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  j["initial"] = {{"nu", st_.initial_nu}, {"z", st_.initial_z}};
  nlohmann::ordered_json f;
  f["nu"] = m.nu;
  f["volume_excess"] = m.volume_excess >= 0 ? nlohmann::ordered_json(m.volume_excess) : nullptr;
  f["nu_max"] = nu_max_ > 0 ? nlohmann::ordered_json(nu_max_) : nullptr;
  f["sigma_applied"] = st_.applied_stress;
  f["sigma_tilde_applied"] = sigma_tilde_of(s_, st_.applied_stress);
  f["sigma_x"] = m.sigma_xx;
  f["sigma_y"] = m.sigma_yy;
  f["sigma_tilde_x"] = sigma_tilde_of(s_, m.sigma_xx);
  f["sigma_tilde_y"] = sigma_tilde_of(s_, m.sigma_yy);
  f["sigma_tilde_piston"] = sigma_tilde_of(s_, m.sigma_piston);
  // σ on the piston over the load it must carry at rest (1 when balanced; null without load).
  f["piston_balance"] = load > 0 ? nlohmann::ordered_json(m.sigma_piston / load) : nullptr;
  f["last_step_converged"] = world_->last_step().converged;
  // The settled rest rule's last window (docs/formats.md): its mean piston speed, kinetic
  // energy per particle and piston stress over the load. The instantaneous balance above
  // jitters with the solver's tolerance; these means are what the rule tested.
  if (st_.rest.windows > 0) {
    f["rest_window"] = {{"piston_speed", st_.rest.last_speed},
                        {"kinetic_energy_per_particle", st_.rest.last_kinetic},
                        {"piston_balance",
                         load > 0 ? nlohmann::ordered_json(st_.rest.last_stress / load) : nullptr}};
  }
  f["z"] = m.z;
  f["z_no_rattlers"] = m.z_no_rattlers;
  f["necks"] = m.necks;
  f["kinetic_energy"] = m.kinetic_energy;
  f["piston_work"] = st_.piston_work;
  f["dissipated_energy"] = dissipated_energy(st_, m.kinetic_energy);
  f["gravity_work"] = st_.gravity_work;
  f["piston_kinetic_energy"] = piston_kinetic_energy(*world_, box_);
  f["drive_work"] = st_.drive_work;
  f["piston_gravity_work"] = st_.piston_gravity_work;
  f["piston_impact_loss"] = st_.piston_impact_loss;
  j["final"] = f;
  j["necks_formed"] = r.necks_formed;
  j["necks_broken"] = r.necks_broken;
  if (s_.protocol.kind == ProtocolKind::quasistatic) j["levels_file"] = "levels.csv";
  write_text_atomically(dir_ / "summary.json", j.dump(2) + "\n");
}

void Run::log_progress(bool force) {
  if (o_.quiet) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_log_).count();
  if (!force && since < (o_.progress ? 0.2 : 5.0)) return;
  last_log_ = now;
  const Measurement m = measure(*world_, box_, nu_max_);
  const double elapsed = std::chrono::duration<double>(now - started_).count();
  const double level_time = static_cast<double>(st_.step - st_.level_start_step) * s_.time_step;
  const double frac = std::min(1.0, level_time / s_.protocol.max_time);
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0.0;
  char line[256];
  std::snprintf(line, sizeof line,
                "step %9llu  t %9.3f  nu %.4f  piston v %+.2e  sweeps %4d  eta <= %.0f s",
                static_cast<unsigned long long>(st_.step), world_->time(), m.nu, m.piston_vy,
                world_->last_step().sweeps, eta);
  if (o_.progress) {
    const int width = 20;
    const int filled = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r[%.*s%*s] %s", filled, "####################", width - filled, "",
                 line);
    if (force) std::fprintf(stderr, "\n");
  } else {
    std::printf("%s\n", line);
    std::fflush(stdout);
  }
}

}  // namespace

int run_scenario(const Scenario& scenario, const RunOptions& options) {
  Run run(scenario, options);
  return run.start_fresh();
}

int run_in_folder(const RunOptions& options) {
  Run run(Scenario{}, options);
  return run.resume();
}

}  // namespace compacta
