// A compaction run of spheres (issue 14; scenario key dimension = 3): the 3D counterpart of
// runner.cpp over World3. The same scenario keys, protocols (shock, vmin, strain, quasistatic),
// rest rule and output files, with the 3D columns (docs/formats.md, "3D runs"). Not yet in 3D:
// checkpoints and --resume, profiles, the energy books, the fractal packing.
#pragma once

#include "runner.hpp"
#include "scenario.hpp"

namespace compacta {

// Runs a 3D scenario (s.dimension == 3) into options.out_dir; RunStatus. RunOptions::on_step is
// not called (its World is 2D); abort_after_steps is honoured.
int run_scenario_3d(const Scenario& s, const RunOptions& options);

// L_x = L_z of a 3D ballistic deposit: box.period_x, or from N and box.aspect_ratio (L_y/L_x)
// with the solid fraction of 3D deposits, N (4/3) π r³ = ν L_x² L_y.
double ballistic_period_3d(const Scenario& s);

}  // namespace compacta
