// Packing files: a plain CSV that a user can write by hand or with any script, read back bit
// for bit (docs/packings.md):
//
//   # compacta packing, 3 disks          comment lines start with '#'
//   # period_x = 40                      required, once, before the header: L_x [length]
//   x,y,radius                           header row, exactly these columns
//   1.5,1,1                              one row per disk [length]
//
// Numbers are written with 17 significant digits, so write → read round-trips exactly.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "packings.hpp"
#include "packings_3d.hpp"

namespace compacta {

// A packing file that cannot be used: what() is "path:line: message".
class PackingFileError : public std::runtime_error {
 public:
  PackingFileError(std::string path, int line, std::string message)
      : std::runtime_error(path + ":" + std::to_string(line) + ": " + message),
        path_(std::move(path)),
        line_(line),
        message_(std::move(message)) {}
  const std::string& path() const { return path_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  std::string path_;
  int line_;
  std::string message_;
};

// Throws std::runtime_error("path: cannot write") if the file cannot be written.
void write_packing_csv(const Packing& p, const std::filesystem::path& path);

// Throws PackingFileError("path:line: message") for a file that cannot be read, a missing or
// repeated period_x, a wrong header, a row without exactly 3 numbers, a non-finite number, a
// radius ≤ 0 or a file without disks. `lines`, if given, receives the line of each disk. Blank
// lines and other comments are skipped; x is used as given (the engine wraps it into [0, L_x)).
Packing read_packing_csv(const std::filesystem::path& path, std::vector<int>* lines = nullptr);

// Spheres (dimension = 3): the same format with a second period and a z column,
//   # period_x = 20
//   # period_z = 20
//   x,y,z,radius
// and the same checks (read_packing_csv_3d); y is vertical, x and z periodic.
void write_packing_csv(const Packing3& p, const std::filesystem::path& path);
Packing3 read_packing_csv_3d(const std::filesystem::path& path, std::vector<int>* lines = nullptr);

}  // namespace compacta
