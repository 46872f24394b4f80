#include "packing_csv.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace compacta {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t from = 0;
  while (true) {
    const auto comma = line.find(',', from);
    fields.push_back(trim(line.substr(from, comma - from)));
    if (comma == std::string_view::npos) return fields;
    from = comma + 1;
  }
}

class Reader {
 public:
  explicit Reader(const std::filesystem::path& path) : path_(path.string()) {}

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw PackingFileError(path_, line, message);
  }

  // A finite number filling the whole field.
  double parse(std::string_view field, int line, const char* what) const {
    double v = 0.0;
    const char* end = field.data() + field.size();
    const auto [ptr, ec] = std::from_chars(field.data(), end, v);
    if (field.empty() || ec != std::errc() || ptr != end) {
      fail(line, std::string(what) + ": '" + std::string(field) + "' is not a number");
    }
    if (!std::isfinite(v)) fail(line, std::string(what) + " must be finite");
    return v;
  }

 private:
  std::string path_;
};

}  // namespace

void write_packing_csv(const Packing& p, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  out << "# compacta packing, " << p.centres.size() << " disks\n";
  out << "# period_x = " << number(p.period_x) << "\n";
  out << "x,y,radius\n";
  for (std::size_t i = 0; i < p.centres.size(); ++i) {
    const double r = i < p.radii.size() ? p.radii[i] : 0.0;
    out << number(p.centres[i].x) << ',' << number(p.centres[i].y) << ',' << number(r) << '\n';
  }
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

namespace {

// The layout of a packing file of one dimension: its periods (comment keys) and its columns.
struct CsvLayout {
  std::vector<std::string> periods;  // "period_x" (2D), "period_x", "period_z" (3D)
  std::vector<std::string> lengths;  // "L_x", "L_z": the periods' names in messages
  std::vector<std::string> columns;  // "x", "y", ["z",] "radius"
  const char* noun;                  // "disks", "spheres"
};

struct CsvPacking {
  std::vector<double> periods;
  std::vector<std::vector<double>> rows;  // one per particle, the columns' values
};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& c : v) s += (s.empty() ? "" : ",") + c;
  return s;
}

CsvPacking read_csv(const std::filesystem::path& path, const CsvLayout& layout,
                    std::vector<int>* lines) {
  const Reader reader(path);
  std::ifstream in(path);
  if (!in) throw PackingFileError(path.string(), 0, "cannot open");
  const std::size_t np = layout.periods.size(), nc = layout.columns.size();
  const std::string header = joined(layout.columns);
  const auto period_line = [&](std::size_t k) {
    return "'# " + layout.periods[k] + " = <" + layout.lengths[k] + ">'";
  };
  CsvPacking p;
  p.periods.assign(np, 0.0);
  std::vector<bool> have_period(np, false);
  bool have_header = false;
  int line_no = 0;
  std::string raw;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    if (line.front() == '#') {
      // "# period_x = L" (and period_z in 3D): the only comments with a meaning.
      const std::string_view body = trim(line.substr(1));
      for (std::size_t k = 0; k < np; ++k) {
        const std::string& key = layout.periods[k];
        if (!body.starts_with(key)) continue;
        const std::string_view rest = trim(body.substr(key.size()));
        if (rest.empty() || rest.front() != '=') reader.fail(line_no, "expected " + period_line(k));
        if (have_header) reader.fail(line_no, key + " must come before the header row");
        if (have_period[k]) reader.fail(line_no, key + " given twice");
        p.periods[k] = reader.parse(trim(rest.substr(1)), line_no, key.c_str());
        if (!(p.periods[k] > 0.0)) reader.fail(line_no, key + " must be positive");
        have_period[k] = true;
      }
      continue;
    }
    const std::vector<std::string_view> fields = split(line);
    if (!have_header) {
      bool ok = fields.size() == nc;
      for (std::size_t c = 0; ok && c < nc; ++c) ok = fields[c] == layout.columns[c];
      if (!ok) {
        reader.fail(line_no,
                    "expected the header row '" + header + "', found '" + std::string(line) + "'");
      }
      for (std::size_t k = 0; k < np; ++k) {
        if (!have_period[k]) {
          reader.fail(line_no, "missing " + period_line(k) + " line before the header row");
        }
      }
      have_header = true;
      continue;
    }
    if (fields.size() != nc) {
      reader.fail(line_no, "expected " + std::to_string(nc) + " values (" + header + "), found " +
                               std::to_string(fields.size()));
    }
    std::vector<double> row(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      row[c] = reader.parse(fields[c], line_no, layout.columns[c].c_str());
    }
    if (!(row[nc - 1] > 0.0)) {
      reader.fail(line_no, "radius must be positive, found " + number(row[nc - 1]));
    }
    if (lines) lines->push_back(line_no);
    p.rows.push_back(std::move(row));
  }
  if (in.bad()) reader.fail(line_no, "read error");
  if (!have_header) {
    std::size_t missing = np;
    for (std::size_t k = 0; k < np && missing == np; ++k) missing = have_period[k] ? np : k;
    reader.fail(line_no, missing == np
                             ? "missing header row '" + header + "'"
                             : "missing " + period_line(missing) + " line and header row");
  }
  if (p.rows.empty()) {
    reader.fail(line_no,
                std::string("no ") + layout.noun + ": the file has no row after the header");
  }
  return p;
}

}  // namespace

Packing read_packing_csv(const std::filesystem::path& path, std::vector<int>* lines) {
  const CsvPacking c =
      read_csv(path, {{"period_x"}, {"L_x"}, {"x", "y", "radius"}, "disks"}, lines);
  Packing p;
  p.period_x = c.periods[0];
  for (const auto& row : c.rows) {
    p.centres.push_back({row[0], row[1]});
    p.radii.push_back(row[2]);
  }
  return p;
}

void write_packing_csv(const Packing3& p, const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  out << "# compacta packing, " << p.centres.size() << " spheres\n";
  out << "# period_x = " << number(p.period_x) << "\n";
  out << "# period_z = " << number(p.period_z) << "\n";
  out << "x,y,z,radius\n";
  for (std::size_t i = 0; i < p.centres.size(); ++i) {
    const double r = i < p.radii.size() ? p.radii[i] : 0.0;
    out << number(p.centres[i].x) << ',' << number(p.centres[i].y) << ',' << number(p.centres[i].z)
        << ',' << number(r) << '\n';
  }
  out.flush();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

Packing3 read_packing_csv_3d(const std::filesystem::path& path, std::vector<int>* lines) {
  const CsvPacking c = read_csv(
      path, {{"period_x", "period_z"}, {"L_x", "L_z"}, {"x", "y", "z", "radius"}, "spheres"},
      lines);
  Packing3 p;
  p.period_x = c.periods[0];
  p.period_z = c.periods[1];
  for (const auto& row : c.rows) {
    p.centres.push_back({row[0], row[1], row[2]});
    p.radii.push_back(row[3]);
  }
  return p;
}

}  // namespace compacta
