#include "scenario_io.hpp"

#include <toml++/toml.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "constants.hpp"
#include "scenario_keys.hpp"

namespace compacta {

std::string ScenarioIssue::text() const {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  s += ": ";
  if (!key.empty()) s += key + ": ";
  return s + message;
}

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string join(const std::vector<ScenarioIssue>& issues) {
  std::string s;
  for (const auto& i : issues) s += (s.empty() ? "" : "\n") + i.text();
  return s;
}

int line_of(const toml::node& n) {
  return static_cast<int>(n.source().begin.line);
}

// Every leaf of the table as (dotted path, node).
void collect(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : t) {
    const std::string path =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) {
      collect(*sub, path, out);
    } else {
      out.emplace_back(path, &v);
    }
  }
}

}  // namespace

ScenarioError::ScenarioError(std::vector<ScenarioIssue> issues)
    : std::runtime_error(join(issues)), issues_(std::move(issues)) {}

Scenario parse_scenario(const std::string& toml_text, const std::string& file_name) {
  toml::table table;
  try {
    table = toml::parse(toml_text, file_name);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(
        {{file_name, static_cast<int>(e.source().begin.line), "", std::string(e.description())}});
  }
  std::map<std::string, const ScenarioKey*> by_path;
  for (const auto& k : scenario_keys()) by_path[k.path] = &k;
  std::vector<std::pair<std::string, const toml::node*>> leaves;
  collect(table, "", leaves);
  Scenario s;
  std::vector<ScenarioIssue> issues;
  for (const auto& [path, node] : leaves) {
    const auto it = by_path.find(path);
    if (it == by_path.end()) {
      issues.push_back({file_name, line_of(*node), path, "unknown key"});
      continue;
    }
    s.key_lines[path] = line_of(*node);
    const std::string err = it->second->read(s, *node);
    if (!err.empty()) issues.push_back({file_name, line_of(*node), path, err});
  }
  if (!issues.empty()) throw ScenarioError(std::move(issues));
  // Spheres need a finer step than disks (run/constants.hpp): the default follows the dimension.
  if (s.dimension == 3 && !s.key_lines.contains("solver.time_step")) s.time_step = kTimeStep3D;
  apply_3d_solver_default(s);
  s.source_dir = std::filesystem::path(file_name).parent_path().string();
  s.source_file = file_name;
  auto more = check_scenario(s, file_name);
  if (!more.empty()) throw ScenarioError(std::move(more));
  return s;
}

Scenario read_scenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError({{path, 0, "", "cannot open the scenario file"}});
  std::stringstream text;
  text << in.rdbuf();
  return parse_scenario(text.str(), path);
}

std::vector<ScenarioIssue> check_scenario(const Scenario& s, const std::string& file) {
  std::vector<ScenarioIssue> issues;
  // A cross-key problem is reported at the line of the first of its keys that the file sets.
  auto issue = [&](std::initializer_list<const char*> keys, std::string message) {
    int line = 0;
    for (const char* k : keys) {
      const auto it = s.key_lines.find(k);
      if (it != s.key_lines.end()) {
        line = it->second;
        break;
      }
    }
    issues.push_back({file, line, *keys.begin(), std::move(message)});
  };
  const double r = s.packing.radius;
  const double fc = s.particles.cohesion_force;
  if (s.box.aspect_ratio == 0.0 && s.box.period_x < min_period_x(s, r)) {
    issue({"box.period_x", "packing.radius", "solver.alert_distance"},
          "the periodic box must be wider than 4 (2 r + alert distance) = " +
              number(min_period_x(s, r)));
  }
  if (s.packing.kind == PackingKind::file) {
    if (s.packing.file.empty()) {
      issue({"packing.file", "packing.kind"}, "packing.kind = \"file\" needs a file");
    } else {
      const auto p = std::filesystem::path(s.source_dir) / s.packing.file;
      if (!std::filesystem::exists(p)) issue({"packing.file"}, "no such file: " + p.string());
    }
  }
  if (s.protocol.kind == ProtocolKind::quasistatic && s.protocol.levels > 1 &&
      !(s.protocol.stress_end > s.protocol.stress_start)) {
    issue({"protocol.stress_end", "protocol.stress_start", "protocol.levels"},
          "must exceed protocol.stress_start");
  }
  if (s.protocol.kind == ProtocolKind::strain && s.protocol.velocity * s.time_step > 0.1 * r) {
    issue({"protocol.velocity", "solver.time_step", "packing.radius"},
          "the piston would move more than 0.1 r per time step");
  }
  if (fc == 0.0) {
    issue({"particles.cohesion_force"},
          "stresses are given as sigma~ = sigma r / F_c: the particles' F_c must be > 0 (for "
          "non-cohesive particles use protocol.kind = \"vmin\" or a tiny F_c; 0 means no "
          "cohesion for floor and piston_wall only)");
  }
  if (s.particles.cohesion_range >= 0.5 * r) {
    issue({"particles.cohesion_range", "packing.radius"},
          "d_c must be small against the radius (< r/2)");
  }
  if (fc > 0.0) {
    // Physical sanity in the scenario's own units: the time t0 = sqrt(rho r^3 / F_c) in which a
    // neck's force moves a disk by its radius, and the weight of a disk against F_c.
    const double t0 = std::sqrt(s.packing.density * r * r * r / fc);
    if (!(s.time_step >= 1e-9 * t0 && s.time_step <= 10.0 * t0)) {
      issue({"solver.time_step", "packing.radius", "packing.density", "particles.cohesion_force"},
            "dt = " + number(s.time_step) +
                " is outside [1e-9, 10] t0, t0 = " + "sqrt(rho r^3 / F_c) = " + number(t0) +
                " (a step that long or that short is no time integration)");
    }
    const double weight = s.gravity * s.packing.density * std::numbers::pi * r * r;
    if (!(weight <= 1e6 * fc)) {
      issue({"gravity", "packing.density", "packing.radius", "particles.cohesion_force"},
            "a disk's weight g rho pi r^2 must not exceed 1e6 F_c (found " + number(weight / fc) +
                " F_c)");
    }
  }
  return issues;
}

double min_period_x(const Scenario& s, double r_max) {
  return 4.0 * (2.0 * r_max + s.solver_alert_distance * s.packing.radius);
}

std::string scenario_value(const Scenario& s, const std::string& path) {
  for (const auto& k : scenario_keys()) {
    if (k.path != path) continue;
    std::string v = k.write(s);
    if (v.size() >= 2 && v.front() == '"') v = v.substr(1, v.size() - 2);
    return v;
  }
  throw std::invalid_argument("no scenario key " + path);
}

std::string write_scenario(const Scenario& s) {
  // Group by table; top-level keys first, as TOML requires.
  std::map<std::string, std::vector<const ScenarioKey*>> tables;
  for (const auto& k : scenario_keys()) {
    const auto dot = k.path.find('.');
    tables[dot == std::string::npos ? "" : k.path.substr(0, dot)].push_back(&k);
  }
  std::string out = "# compacta scenario, fully resolved (every key, defaults included)\n";
  for (const auto& [table, keys] : tables) {
    if (!table.empty()) out += "\n[" + table + "]\n";
    for (const auto* k : keys) {
      const auto dot = k->path.find('.');
      const std::string name = dot == std::string::npos ? k->path : k->path.substr(dot + 1);
      out += name + " = " + k->write(s) + "  # " + k->help +
             (k->unit == "-" ? "" : " [" + k->unit + "]") + "\n";
    }
  }
  return out;
}

}  // namespace compacta
