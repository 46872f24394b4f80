// Compaction runs end to end: each protocol does what it says, the energy books balance, the
// outputs are complete, and a run killed at any moment resumes to the same bits.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "run_support.hpp"
#include "runner.hpp"
#include "scenario_io.hpp"

namespace compacta {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  return testing_support::fresh_test_dir("runner_", name);
}

using testing_support::read_file;

using testing_support::read_json;

std::vector<std::vector<double>> read_csv(const fs::path& p, std::vector<std::string>& header) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);
  header.clear();
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) row.push_back(std::strtod(c.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == name) return k;
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// A small cohesive deposit: 30 disks in a box 10 r wide.
Scenario small_scenario(ProtocolKind kind) {
  Scenario s;
  s.packing.count = 30;
  s.box.period_x = 10.0;
  s.protocol.kind = kind;
  s.protocol.stress = 1.0;
  s.protocol.max_time = 60.0;
  s.protocol.rest_time = 0.3;
  s.time_step = 1e-2;
  s.solver.tolerance = 1e-6;
  s.solver.max_sweeps = 300;
  s.output.series_interval = 0.05;
  s.output.profile_interval = 0.5;
  s.output.profile_bins = 8;
  s.output.checkpoint_steps = 100;
  s.output.png = true;
  return s;
}

RunOptions quiet_options(const fs::path& dir) {
  RunOptions o;
  o.out_dir = dir.string();
  o.quiet = true;
  return o;
}

// The settled rule (window means) ends a shock no later than the per-step rule, at the same
// solid fraction to 10⁻³, with the particles carrying the load to 5 % on the window's mean. (At
// N = 400 and ε = 10⁻³ the per-step rule never ended the run, docs/formats.md; this small case
// comes to rest under both.)
TEST(Runner, SettledRuleEndsAShockNoLaterThanTheStrictRuleAtTheSameSolidFraction) {
  Scenario s = small_scenario(ProtocolKind::shock);
  s.solver.tolerance = 1e-3;
  s.output.png = false;
  s.protocol.rest_rule = RestRule::strict;
  const fs::path strict_dir = fresh_dir("loose_strict");
  ASSERT_EQ(run_scenario(s, quiet_options(strict_dir)), kRunOk);
  const auto js = read_json(strict_dir / "summary.json");
  s.protocol.rest_rule = RestRule::settled;
  const fs::path settled_dir = fresh_dir("loose_settled");
  ASSERT_EQ(run_scenario(s, quiet_options(settled_dir)), kRunOk);
  const auto j = read_json(settled_dir / "summary.json");
  EXPECT_EQ(j["status"], "finished");
  EXPECT_LE(j["time"].get<double>(), js["time"].get<double>());
  EXPECT_NEAR(j["final"]["nu"].get<double>(), js["final"]["nu"].get<double>(), 1e-3);
  EXPECT_NEAR(j["final"]["rest_window"]["piston_balance"].get<double>(), 1.0, 0.05);
}

TEST(Runner, ShockRunComesToRestUnderThePistonStressAndWritesEveryOutput) {
  const fs::path dir = fresh_dir("shock");
  Scenario s = small_scenario(ProtocolKind::shock);
  s.solver.tolerance = 1e-8;
  s.solver.max_sweeps = 2000;
  // The per-step rule: the statics below hold to 1e-4 only when every step of the window is
  // still (the settled rule ends on window means, 0.1 % off here).
  s.protocol.rest_rule = RestRule::strict;
  ASSERT_EQ(run_scenario(s, quiet_options(dir)), kRunOk);
  for (const char* f : {"scenario.toml", "series.csv", "profiles.csv", "summary.json",
                        "particles.pvd", "contacts.pvd", "checkpoint.bin", "initial.png",
                        "final.png", "initial_packing.csv", "final_packing.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  EXPECT_TRUE(fs::exists(dir / "vtk" / "particles_000000.vtp"));
  const auto j = read_json(dir / "summary.json");
  EXPECT_EQ(j["status"], "finished");
  EXPECT_TRUE(j["at_rest"].get<bool>());
  const double nu0 = j["initial"]["nu"].get<double>();
  const double nu = j["final"]["nu"].get<double>();
  EXPECT_GT(nu, nu0);   // compacted
  EXPECT_LT(nu, 0.91);  // below hexagonal close packing
  // At rest the mean σ_yy equals the piston stress (PHYSICS.md §7), and the particles push the
  // piston back with it.
  EXPECT_NEAR(j["final"]["sigma_y"].get<double>(), 1.0, 1e-4);
  EXPECT_NEAR(j["final"]["sigma_tilde_piston"].get<double>(), 1.0, 1e-4);
  // The resolved scenario reproduces the settings.
  const Scenario back = read_scenario((dir / "scenario.toml").string());
  EXPECT_EQ(write_scenario(back), read_file(dir / "scenario.toml"));
}

TEST(Runner, AStillPackingWhoseSolverStopsAtTheSweepCapIsNotAtRest) {
  // Forces of a step stopped at max_sweeps are no solution: however still the packing, the
  // run must not call it at rest (it ends at max_time, flagged), and the summary says the
  // stress balance it reached.
  const fs::path dir = fresh_dir("capped");
  Scenario s = small_scenario(ProtocolKind::shock);
  s.solver.tolerance = 1e-12;  // never met on a statically indeterminate pile
  s.solver.max_sweeps = 50;
  s.protocol.max_time = 8.0;
  s.protocol.rest_energy = 1e12;  // the kinetic criteria alone would stop at once
  s.protocol.rest_velocity = 1e12;
  ASSERT_EQ(run_scenario(s, quiet_options(dir)), kRunOk);
  const auto j = read_json(dir / "summary.json");
  EXPECT_FALSE(j["at_rest"].get<bool>());
  EXPECT_FALSE(j["final"]["last_step_converged"].get<bool>());
  EXPECT_NEAR(j["time"].get<double>(), 8.0, 0.02);
}

TEST(Runner, ARestingRunCarriesThePistonLoad) {
  // At rest the particles hold the piston with the applied stress (piston_balance = 1 within
  // rest_stress_tolerance), and the run gets there well before max_time.
  const fs::path dir = fresh_dir("balance");
  Scenario s = small_scenario(ProtocolKind::shock);
  s.solver.tolerance = 1e-6;
  s.solver.max_sweeps = 5000;
  s.protocol.rest_stress_tolerance = 1e-3;
  ASSERT_EQ(run_scenario(s, quiet_options(dir)), kRunOk);
  const auto j = read_json(dir / "summary.json");
  ASSERT_TRUE(j["at_rest"].get<bool>());
  EXPECT_NEAR(j["final"]["piston_balance"].get<double>(), 1.0, 1e-3);
  EXPECT_TRUE(j["final"]["last_step_converged"].get<bool>());
  EXPECT_LT(j["time"].get<double>(), 0.9 * s.protocol.max_time);
}

TEST(Runner, EnergyBooksBalance) {
  // Energy bookkeeping (PHYSICS.md §7): dissipated = piston work − kinetic energy gained. For a
  // force-driven piston that ends at rest the work it does on the particles is F |Δy| minus the
  // energy implicit Euler dissipates on the piston itself, ½ M_p Σ (Δv_p)² ≥ 0 (O(Δt)).
  const fs::path dir = fresh_dir("energy");
  Scenario s = small_scenario(ProtocolKind::shock);
  ASSERT_EQ(run_scenario(s, quiet_options(dir)), kRunOk);
  std::vector<std::string> h;
  const auto rows = read_csv(dir / "series.csv", h);
  ASSERT_GT(rows.size(), 10u);
  const auto& first = rows.front();
  const auto& last = rows.back();
  const double force = 1.0 * s.box.period_x;  // σ̃ = 1, F_c = r = 1
  const double drop = first[column(h, "piston_y")] - last[column(h, "piston_y")];
  const double work = last[column(h, "piston_work")];
  EXPECT_GT(drop, 0.0);
  EXPECT_LE(work, force * drop * (1 + 1e-12));
  EXPECT_GT(work, 0.9 * force * drop);  // measured 0.964 at Δt = 1e-2
  for (const auto& r : rows) {
    const double kinetic = r[column(h, "kinetic_energy")];
    EXPECT_NEAR(r[column(h, "dissipated_energy")], r[column(h, "piston_work")] - kinetic,
                1e-9 * (1 + std::abs(r[column(h, "piston_work")])));
    EXPECT_GE(r[column(h, "dissipated_energy")], -1e-9);  // rigid contacts only dissipate
  }
}

TEST(Runner, StrainControlMovesThePistonAtTheSetVelocityAndMeasuresBothStresses) {
  const fs::path dir = fresh_dir("strain");
  Scenario s = small_scenario(ProtocolKind::strain);
  s.protocol.velocity = 0.2;
  s.protocol.final_solid_fraction = 0.6;
  s.protocol.max_time = 200.0;
  ASSERT_EQ(run_scenario(s, quiet_options(dir)), kRunOk);
  std::vector<std::string> h;
  const auto rows = read_csv(dir / "series.csv", h);
  ASSERT_GT(rows.size(), 5u);
  for (const auto& r : rows) {
    // y_p(t) = y_p(0) − v t exactly (the piston's velocity is prescribed).
    EXPECT_NEAR(r[column(h, "piston_y")], rows.front()[column(h, "piston_y")] - 0.2 * r[0], 1e-9);
  }
  const auto& last = rows.back();
  EXPECT_GE(last[column(h, "nu")], 0.6);
  EXPECT_LT(last[column(h, "nu")], 0.62);
  EXPECT_GT(last[column(h, "sigma_yy")], 0.0);
  EXPECT_GT(last[column(h, "sigma_xx")], 0.0);
  EXPECT_EQ(read_json(dir / "summary.json")["status"], "finished");
}

TEST(Runner, VminWithoutCohesionCompactsFurtherThanTheCohesiveRun) {
  const fs::path a = fresh_dir("vmin_cohesive");
  const fs::path b = fresh_dir("vmin");
  Scenario s = small_scenario(ProtocolKind::shock);
  ASSERT_EQ(run_scenario(s, quiet_options(a)), kRunOk);
  s.protocol.kind = ProtocolKind::vmin;
  ASSERT_EQ(run_scenario(s, quiet_options(b)), kRunOk);
  const auto ja = read_json(a / "summary.json");
  const auto jb = read_json(b / "summary.json");
  const double nu_max = jb["final"]["nu_max"].get<double>();
  EXPECT_EQ(nu_max, jb["final"]["nu"].get<double>());
  EXPECT_GT(nu_max, ja["final"]["nu"].get<double>());
  EXPECT_GT(jb["final"]["volume_excess"].get<double>(), -1e-12);
}

TEST(Runner, QuasistaticRecordsEveryRelaxedLevel) {
  const fs::path dir = fresh_dir("quasistatic");
  Scenario s = small_scenario(ProtocolKind::quasistatic);
  s.protocol.stress_start = 0.2;
  s.protocol.stress_end = 2.0;
  s.protocol.levels = 3;
  s.protocol.max_time = 100.0;
  ASSERT_EQ(run_scenario(s, quiet_options(dir)), kRunOk);
  std::vector<std::string> h;
  const auto rows = read_csv(dir / "levels.csv", h);
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    // σ̃_k = σ̃_start (σ̃_end/σ̃_start)^(k/(n−1)).
    EXPECT_NEAR(rows[k][column(h, "sigma_tilde")],
                0.2 * std::pow(10.0, static_cast<double>(k) / 2.0), 1e-12);
    EXPECT_EQ(rows[k][column(h, "at_rest")], 1.0);
    // Relaxed at each level: the particles carry the piston stress.
    EXPECT_NEAR(rows[k][column(h, "sigma_tilde_piston")], rows[k][column(h, "sigma_tilde")],
                2e-2 * rows[k][column(h, "sigma_tilde")]);
    if (k > 0) {
      EXPECT_GE(rows[k][column(h, "nu")], rows[k - 1][column(h, "nu")] - 1e-9);
    }
  }
}

TEST(Runner, SameScenarioAndSeedGiveTheSameBits) {
  const fs::path a = fresh_dir("det_a");
  const fs::path b = fresh_dir("det_b");
  const Scenario s = small_scenario(ProtocolKind::shock);
  ASSERT_EQ(run_scenario(s, quiet_options(a)), kRunOk);
  ASSERT_EQ(run_scenario(s, quiet_options(b)), kRunOk);
  EXPECT_EQ(read_file(a / "series.csv"), read_file(b / "series.csv"));
  EXPECT_EQ(read_file(a / "profiles.csv"), read_file(b / "profiles.csv"));
}

TEST(Runner, AnExistingOutputFolderIsNotOverwritten) {
  const fs::path dir = fresh_dir("existing");
  fs::create_directories(dir);
  std::ofstream(dir / "precious.txt") << "keep me";
  EXPECT_EQ(run_scenario(small_scenario(ProtocolKind::shock), quiet_options(dir)), kRunBadInput);
  EXPECT_EQ(read_file(dir / "precious.txt"), "keep me");
  EXPECT_FALSE(fs::exists(dir / "series.csv"));
}

TEST(Runner, NanStopsTheRunWithTheLastGoodCheckpointKept) {
  const fs::path dir = fresh_dir("nan");
  RunOptions o = quiet_options(dir);
  o.fault_at_step = 250;
  ASSERT_EQ(run_scenario(small_scenario(ProtocolKind::shock), o), kRunDiverged);
  EXPECT_EQ(read_json(dir / "summary.json")["status"], "diverged");
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  // The checkpoint is from before the fault (step 200) and the run continues from it.
  RunOptions r = quiet_options(dir);
  r.resume = true;
  EXPECT_EQ(run_in_folder(r), kRunOk);
  EXPECT_EQ(read_json(dir / "summary.json")["status"], "finished");
}

// Compares the two run folders file by file (summary.json without its wall time).
void expect_same_results(const fs::path& a, const fs::path& b) {
  for (const char* f : {"series.csv", "profiles.csv", "levels.csv", "particles.pvd"}) {
    EXPECT_EQ(read_file(a / f), read_file(b / f)) << f;
  }
  for (const auto& e : fs::directory_iterator(a / "vtk")) {
    EXPECT_EQ(read_file(e.path()), read_file(b / "vtk" / e.path().filename())) << e.path();
  }
  auto ja = read_json(a / "summary.json");
  auto jb = read_json(b / "summary.json");
  ja.erase("wall_time_s");
  jb.erase("wall_time_s");
  EXPECT_EQ(ja, jb);
}

Scenario resume_scenario() {
  Scenario s = small_scenario(ProtocolKind::quasistatic);
  s.protocol.stress_start = 0.1;
  s.protocol.stress_end = 1.0;
  s.protocol.levels = 3;
  s.protocol.max_time = 10.0;
  s.output.vtk_interval = 0.5;
  s.output.series_interval = 0.02;
  s.output.checkpoint_steps = 37;
  return s;
}

TEST(Runner, InterruptedRunResumesBitIdentical) {
  const fs::path whole = fresh_dir("whole");
  const fs::path cut = fresh_dir("cut");
  const Scenario s = resume_scenario();
  ASSERT_EQ(run_scenario(s, quiet_options(whole)), kRunOk);
  // Stopped abruptly after 1000 steps (between checkpoints), then resumed, twice.
  RunOptions o = quiet_options(cut);
  o.abort_after_steps = 400;
  ASSERT_EQ(run_scenario(s, o), kRunAborted);
  o.resume = true;
  ASSERT_EQ(run_in_folder(o), kRunAborted);
  o.abort_after_steps = -1;
  ASSERT_EQ(run_in_folder(o), kRunOk);
  expect_same_results(whole, cut);
}

TEST(Runner, RunKilledByASignalResumesBitIdentical) {
  // The real thing: `compacta run` in its own process, killed with SIGKILL mid-way.
  const fs::path whole = fresh_dir("signal_whole");
  const fs::path cut = fresh_dir("signal_cut");
  const fs::path scenario_file = fresh_dir("signal_scenario.toml");
  { std::ofstream(scenario_file) << write_scenario(resume_scenario()); }
  const std::string exe = COMPACTA_EXE;
  ASSERT_EQ(std::system((exe + " run " + scenario_file.string() + " --out " + whole.string() +
                         " >/dev/null")
                            .c_str()),
            0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = open("/dev/null", 1);
    dup2(null, 1);
    execl(exe.c_str(), exe.c_str(), "run", scenario_file.c_str(), "--out", cut.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it once a few checkpoints have been written (series.csv has grown past 100 rows).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(cut / "series.csv") && fs::file_size(cut / "series.csv") > 40000) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  ASSERT_EQ(std::system((exe + " run --resume " + cut.string() + " >/dev/null").c_str()), 0);
  expect_same_results(whole, cut);
}

}  // namespace
}  // namespace compacta
