#include "setup_check.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "packing_csv.hpp"
#include "packing_setup.hpp"
#include "world.hpp"

namespace compacta {

namespace {

// The keys behind a refusal of the packing builder: the first one the file sets is named.
std::vector<const char*> packing_keys(const Scenario& s) {
  switch (s.packing.kind) {
    case PackingKind::ballistic:
      if (s.box.aspect_ratio > 0.0) {
        return {"box.aspect_ratio", "packing.count", "packing.capture_distance", "packing.kind"};
      }
      return {"packing.capture_distance", "box.period_x", "packing.count", "packing.kind"};
    case PackingKind::fractal:
      return {"packing.fractal_levels", "packing.fractal_base_block", "packing.fractal_tiles_x",
              "packing.fractal_generator", "packing.kind"};
    case PackingKind::file:
      return {"packing.file", "packing.kind"};
  }
  return {"packing.kind"};
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

ScenarioIssue issue_at(const Scenario& s, const std::vector<const char*>& keys,
                       std::string message) {
  for (const char* k : keys) {
    const auto it = s.key_lines.find(k);
    if (it != s.key_lines.end()) return {s.source_file, it->second, k, std::move(message)};
  }
  return {s.source_file, 0, keys.front(), std::move(message)};
}

}  // namespace

std::vector<ScenarioIssue> check_setup(const Scenario& s, Packing* packing) {
  std::vector<ScenarioIssue> issues = check_scenario(s, s.source_file);
  if (!issues.empty()) return issues;
  const std::vector<const char*> keys = packing_keys(s);
  if (s.packing.kind == PackingKind::ballistic) {
    const double period_x = ballistic_period_x(s);
    const double least = std::max(min_period_x(s, s.packing.radius),
                                  2.0 * (2.0 * s.packing.radius + s.packing.capture_distance));
    if (!(period_x >= least)) {
      issues.push_back(issue_at(s, keys,
                                "the deposit's periodic box L_x = " + number(period_x) +
                                    " is narrower than max(4 (2 r + alert distance), 2 (2 r + "
                                    "capture distance)) = " +
                                    number(least) + " (more disks or a smaller aspect ratio)"));
      return issues;
    }
  }
  try {
    Packing p = make_initial_packing(s);
    if (s.packing.kind == PackingKind::file) {
      // Geometry of a packing file: every disk inside the box, on or above the floor y = 0 (up
      // to 1 % of r of overlap, what a written final packing may carry).
      const auto path = std::filesystem::path(s.source_dir) / s.packing.file;
      std::vector<int> lines;
      read_packing_csv(path, &lines);
      for (std::size_t k = 0; k < p.centres.size(); ++k) {
        if (p.centres[k].y < 0.99 * p.radii[k]) {
          issues.push_back({path.string(), lines[k], "packing.file",
                            "the disk reaches below the floor (y = " + number(p.centres[k].y) +
                                " < radius " + number(p.radii[k]) + ")"});
        }
      }
      if (!issues.empty()) return issues;
    }
    if (p.centres.empty()) {
      issues.push_back(issue_at(s, keys, "the packing has no disks"));
      return issues;
    }
    const double r_max = *std::max_element(p.radii.begin(), p.radii.end());
    if (p.period_x < min_period_x(s, r_max)) {
      issues.push_back(issue_at(s, keys,
                                "the packing's periodic box L_x = " + number(p.period_x) +
                                    " is narrower than 4 (2 r_max + alert distance) = " +
                                    number(min_period_x(s, r_max))));
      return issues;
    }
    World world(world_settings(s, p.period_x));
    place_packing(world, s, p);
    if (packing) *packing = std::move(p);
  } catch (const PackingFileError& e) {
    issues.push_back({e.path(), e.line(), "packing.file", e.message()});
  } catch (const std::exception& e) {
    issues.push_back(issue_at(s, keys, e.what()));
  }
  return issues;
}

}  // namespace compacta
