#include "runner.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "checkpoint_file.hpp"
#include "divergence.hpp"
#include "energy_books.hpp"
#include "measure.hpp"
#include "output_files.hpp"
#include "output_schedule.hpp"
#include "packing_csv.hpp"
#include "packing_setup.hpp"
#include "progress.hpp"
#include "protocol.hpp"
#include "run_folder.hpp"
#include "run_state.hpp"
#include "runner_3d.hpp"
#include "scenario_io.hpp"
#include "setup_check.hpp"
#include "summary.hpp"
#include "version.hpp"

namespace compacta {

namespace fs = std::filesystem;

namespace {

class Run {
 public:
  Run(const Scenario& s, const RunOptions& o)
      : s_(s), o_(o), dir_(o.out_dir), progress_(o.quiet, o.progress) {}

  int start_fresh();
  int resume();

 private:
  int begin();  // from the resolved scenario: packing, first outputs, first checkpoint, loop
  int loop();
  std::string step();  // one step and its books; what went wrong, or "" when nothing did
  int stop_diverged(const std::string& why);
  void write_due_outputs(const OutputSchedule& every, bool running);
  void write_final_outputs(const OutputSchedule& every);
  const char* finished_status() const { return st_.finished == 1 ? "finished" : "time_limit"; }
  void write_series_row();
  void write_profile();
  void write_vtk_frame();
  void write_frame_picture();
  // The disks as a packing file (packing.kind = "file" starts a run from it).
  void write_packing(const fs::path& path) const;
  void write_checkpoint();
  void read_checkpoint();
  void write_summary(const char* status) const;
  void log_progress(bool force) { progress_.log(*world_, box_, s_, st_, nu_max_, started_, force); }
  RunStep step_report(bool last) const {
    return {.step = st_.step,
            .time = world_->time(),
            .floor = st_.floor,
            .piston = st_.piston,
            .sigma_tilde_applied = sigma_tilde_of(s_, st_.applied_stress),
            .level = st_.level,
            .last = last};
  }
  void open_outputs(bool append) {
    files_.open(dir_, append, st_.series_bytes, st_.profiles_bytes, st_.levels_bytes);
  }

  Scenario s_;
  RunOptions o_;
  fs::path dir_;
  std::unique_ptr<World> world_;
  scenes::CompactionBox box_;
  RunState st_;
  std::vector<double> vtk_times_;
  double nu_max_ = 0.0;
  OutputFiles files_;
  // Wall time since the last checkpoint (which adds it to st_.wall_seconds).
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  ProgressLog progress_;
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
  if (!open_fresh_folder(dir_, lock_)) return kRunBadInput;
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
  if (s_.dimension == 3) {
    std::fprintf(stderr, "%s: a 3D run cannot resume yet (no 3D checkpoints); start it again\n",
                 dir_.c_str());
    return kRunBadInput;
  }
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

// The run, step by step: step, protocol, outputs, and the observer's and the tests' stops;
// then the final outputs and summary.
int Run::loop() {
  const OutputSchedule every(s_);
  bool running = true;
  while (running) {
    const std::string why = step();
    if (!why.empty()) return stop_diverged(why);
    running = step_protocol(*world_, box_, s_, st_, nu_max_, files_);
    write_due_outputs(every, running);
    log_progress(false);
    if (o_.on_step && !o_.on_step(*world_, step_report(!running))) {
      files_.flush();
      return kRunAborted;
    }
    if (o_.abort_after_steps >= 0 &&
        steps_this_session_ >= static_cast<std::uint64_t>(o_.abort_after_steps)) {
      return kRunAborted;  // as if killed: no final outputs, files as they are
    }
  }
  write_final_outputs(every);
  log_progress(true);
  // summary.json first: a checkpoint that says "finished" implies the summary exists (killed
  // between the two, --resume runs the end again from the last periodic checkpoint).
  write_summary(finished_status());
  write_checkpoint();  // the finished state, so --resume says it is done
  return kRunOk;
}

std::string Run::step() {
  const PistonBefore before = piston_before(*world_, box_);
  if (o_.fault_at_step >= 0 && st_.step == static_cast<std::uint64_t>(o_.fault_at_step)) {
    const BodyId d = box_.disks.front();
    world_->set_velocity(d, {o_.fault_velocity, 0.0}, 0.0);  // test hook: a blow-up
  }
  try {
    world_->step();
    ++st_.step;
    ++steps_this_session_;
    book_step(*world_, box_, s_, before, st_);
    return divergence(*world_, box_, s_, st_);
  } catch (const std::runtime_error& e) {
    // The engine refuses a state it cannot step (a periodic box narrower than what a body
    // crosses in one step): a blow-up like any other.
    return std::string("the engine stopped: ") + e.what();
  }
}

int Run::stop_diverged(const std::string& why) {
  files_.flush();
  std::fprintf(stderr,
               "compacta: the run diverged at step %llu (t = %g): %s\nthe last good "
               "checkpoint is kept in %s\n",
               static_cast<unsigned long long>(st_.step), world_->time(), why.c_str(),
               (dir_ / "checkpoint.bin").c_str());
  write_summary("diverged");
  return kRunDiverged;
}

void Run::write_due_outputs(const OutputSchedule& every, bool running) {
  const std::uint64_t n = st_.step;
  if (OutputSchedule::due(every.series, n)) write_series_row();
  if (OutputSchedule::due(every.profile, n)) write_profile();
  if (OutputSchedule::due(every.vtk, n)) write_vtk_frame();
  if (OutputSchedule::due(every.png, n)) write_frame_picture();
  // The last state is checkpointed once the summary is written (loop).
  if (running && OutputSchedule::due(every.checkpoint, n)) write_checkpoint();
}

// The last state in the series and the frames, unless the schedule has just written it.
void Run::write_final_outputs(const OutputSchedule& every) {
  if (!OutputSchedule::due(every.series, st_.step)) write_series_row();
  if (!OutputSchedule::due(every.vtk, st_.step)) write_vtk_frame();
  if (s_.output.png) write_picture(*world_, box_, dir_ / "final.png");
  write_packing(dir_ / "final_packing.csv");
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
  files_.flush();
  files_.sizes(st_.series_bytes, st_.profiles_bytes, st_.levels_bytes);
  st_.wall_seconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  started_ = std::chrono::steady_clock::now();
  write_checkpoint_file(dir_, s_, *world_, st_, nu_max_, vtk_times_);
}

void Run::read_checkpoint() {
  ResumePoint r = read_checkpoint_file(dir_, s_);
  st_ = r.checkpoint.run;
  nu_max_ = r.checkpoint.nu_max;
  vtk_times_ = std::move(r.checkpoint.vtk_times);
  world_ = std::move(r.world);
  box_.floor = {st_.floor};
  box_.piston = {st_.piston};
  box_.disks.clear();
  for (const auto d : world_->bodies().disks) box_.disks.push_back({d});
}

void Run::write_summary(const char* status) const {
  const double wall_seconds =
      st_.wall_seconds +
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  compacta::write_summary(dir_, *world_, box_, s_, st_, nu_max_, status, wall_seconds);
}

}  // namespace

int run_scenario(const Scenario& scenario, const RunOptions& options) {
  if (scenario.dimension == 3) return run_scenario_3d(scenario, options);
  Run run(scenario, options);
  return run.start_fresh();
}

int run_in_folder(const RunOptions& options) {
  Run run(Scenario{}, options);
  return run.resume();
}

}  // namespace compacta
