// Reading, validating and writing scenario files (TOML).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "scenario.hpp"

namespace compacta {

// A problem with the input: "file:line: key: message" (line 0 when it has none).
struct ScenarioIssue {
  std::string file;
  int line = 0;
  std::string key;
  std::string message;
  std::string text() const;
};

class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(std::vector<ScenarioIssue> issues);
  const std::vector<ScenarioIssue>& issues() const { return issues_; }

 private:
  std::vector<ScenarioIssue> issues_;
};

// Parses a scenario file over the defaults; throws ScenarioError naming file, line and key for
// a syntax error, an unknown key, a wrong type, a value out of range or an impossible setup.
Scenario read_scenario(const std::string& path);
Scenario parse_scenario(const std::string& toml_text, const std::string& file_name);

// Consistency of a whole scenario (geometry, protocol parameters, physical sanity ranges);
// issues carry the key and its line (for a cross-key issue, the line of one of its keys).
std::vector<ScenarioIssue> check_scenario(const Scenario& s, const std::string& file_name);

// The narrowest periodic box the engine accepts for disks up to radius r_max:
// 4 (2 r_max + alert distance), the alert distance being solver.alert_distance × r.
double min_period_x(const Scenario& s, double r_max);

// The value of one key as text (strings without quotes).
std::string scenario_value(const Scenario& s, const std::string& path);

// The fully resolved scenario, every key with its value, unit and meaning as comments.
std::string write_scenario(const Scenario& s);

}  // namespace compacta
