// Helpers of the tests that run scenarios into folders: a fresh folder per test, file contents.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace compacta::testing_support {

// An empty folder under the test temp directory; `prefix` keeps the test files apart (ctest runs
// them in parallel).
inline std::filesystem::path fresh_test_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d = std::filesystem::path(testing::TempDir()) / (prefix + name);
  std::filesystem::remove_all(d);
  return d;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  return nlohmann::json::parse(read_file(p));
}

}  // namespace compacta::testing_support
