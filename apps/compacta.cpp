// compacta: the command line. `compacta run SCENARIO.toml --out DIR`, `compacta run --resume DIR`,
// `compacta check SCENARIO.toml`, `compacta settings [--json]`. The scenario keys listed by --help
// come from the same list the parser uses (run/scenario_keys.cpp); the engine settings listed by
// `compacta settings` from src/settings_fields.hpp.
#include <unistd.h>
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "runner.hpp"
#include "scenario_io.hpp"
#include "scenario_keys.hpp"
#include "settings_listing.hpp"
#include "setup_check.hpp"
#include "version.hpp"

namespace {

// Studies are batches of ordinary runs plus fits and figures, done by the project's analysis
// package (analysis/compacta_analysis) under Debian's Python; it calls this executable back
// for each run.
int run_study(const std::vector<std::string>& args) {
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) return 1;
  self[n] = 0;
  const std::string path = std::string(COMPACTA_SOURCE_DIR) + "/analysis";
  setenv("PYTHONPATH", path.c_str(), 1);
  std::vector<std::string> argv_s = {"/usr/bin/python3", "-m", "compacta_analysis", "study"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  argv_s.push_back("--compacta");
  argv_s.push_back(self);
  std::vector<char*> argv_c;
  for (auto& a : argv_s) argv_c.push_back(a.data());
  argv_c.push_back(nullptr);
  execv(argv_c[0], argv_c.data());
  std::perror("compacta study: cannot start /usr/bin/python3");
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace compacta;
  CLI::App app{"compacta: Contact Dynamics compaction of cohesive powders"};
  app.set_version_flag("--version", version());
  app.require_subcommand(1);
  const std::string keys = "\nScenario keys (TOML, key = default):\n" + describe_scenario_keys();

  std::string scenario_path;
  RunOptions options;
  auto* run = app.add_subcommand("run", "run a scenario and write its outputs to a folder");
  run->add_option("scenario", scenario_path, "scenario file (TOML)");
  run->add_option("--out", options.out_dir, "output folder (must not exist or be empty)");
  std::string resume_dir;
  run->add_option("--resume", resume_dir, "continue the interrupted run in this folder");
  run->footer(keys);

  auto* study = app.add_subcommand(
      "study",
      "run a study of the paper (shock, quasistatic, strain, vmin, front, fractal, laws, "
      "convergence, ...; in 3D shock3d, quasistatic3d, torque3d) and write its data, figures and "
      "report; see docs/studies.md and `python3 -m compacta_analysis list`");
  // Everything after `study` goes to the analysis package unchanged and in order (a
  // positional option here would take the name and reorder it behind the flags).
  study->prefix_command();
  study->footer(
      "usage: compacta study NAME --out DIR [--quick | --demo] [--jobs N] [--executor local|mpi] "
      "[--only GLOB] [--analyse-only]\n  on MPI: mpiexec --enable-recovery -n P compacta study "
      "NAME "
      "--executor mpi --out DIR (docs/cluster.md)");

  std::string check_path;
  auto* check = app.add_subcommand("check", "validate a scenario without running it");
  check->add_option("scenario", check_path, "scenario file (TOML)")->required();
  auto* settings = app.add_subcommand(
      "settings", "list every engine setting: type, unit, default, range, scenario key");
  bool settings_as_json = false;
  settings->add_flag("--json", settings_as_json,
                     "print the scenario keys' defaults and the constants of the runs as JSON "
                     "(analysis/compacta_analysis/compacta_defaults.json)");
  app.footer(keys);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (study->parsed()) {
      return run_study(study->remaining());
    }
    if (settings->parsed()) {
      std::printf("%s", (settings_as_json ? settings_json() : describe_engine_settings()).c_str());
      return 0;
    }
    if (check->parsed()) {
      // Everything `run` checks, packing files and the packing itself included.
      const std::vector<ScenarioIssue> issues = check_setup(read_scenario(check_path));
      if (!issues.empty()) throw ScenarioError(issues);
      std::printf("%s: valid\n", check_path.c_str());
      return 0;
    }
    options.progress = isatty(STDERR_FILENO) != 0;
    if (!resume_dir.empty()) {
      if (!scenario_path.empty() || !options.out_dir.empty()) {
        std::fprintf(stderr, "compacta run --resume DIR takes no scenario and no --out\n");
        return 2;
      }
      options.out_dir = resume_dir;
      options.resume = true;
      return run_in_folder(options);
    }
    if (scenario_path.empty() || options.out_dir.empty()) {
      std::fprintf(stderr, "compacta run needs a scenario and --out DIR (see --help)\n");
      return 2;
    }
    return run_scenario(read_scenario(scenario_path), options);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compacta: %s\n", e.what());
    return 1;
  }
}
