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

Packing read_packing_csv(const std::filesystem::path& path, std::vector<int>* lines) {
  const Reader reader(path);
  std::ifstream in(path);
  if (!in) throw PackingFileError(path.string(), 0, "cannot open");

  Packing p;
  bool have_period = false;
  bool have_header = false;
  int line_no = 0;
  std::string raw;
  while (std::getline(in, raw)) {
    ++line_no;
    const std::string_view line = trim(raw);
    if (line.empty()) continue;
    if (line.front() == '#') {
      // "# period_x = L": the only comment with a meaning.
      const std::string_view body = trim(line.substr(1));
      constexpr std::string_view key = "period_x";
      if (!body.starts_with(key)) continue;
      const std::string_view rest = trim(body.substr(key.size()));
      if (rest.empty() || rest.front() != '=') {
        reader.fail(line_no, "expected '# period_x = <L_x>'");
      }
      if (have_header) reader.fail(line_no, "period_x must come before the header row");
      if (have_period) reader.fail(line_no, "period_x given twice");
      p.period_x = reader.parse(trim(rest.substr(1)), line_no, "period_x");
      if (!(p.period_x > 0.0)) reader.fail(line_no, "period_x must be positive");
      have_period = true;
      continue;
    }
    const std::vector<std::string_view> fields = split(line);
    if (!have_header) {
      if (fields.size() != 3 || fields[0] != "x" || fields[1] != "y" || fields[2] != "radius") {
        reader.fail(line_no,
                    "expected the header row 'x,y,radius', found '" + std::string(line) + "'");
      }
      if (!have_period) {
        reader.fail(line_no, "missing '# period_x = <L_x>' line before the header row");
      }
      have_header = true;
      continue;
    }
    if (fields.size() != 3) {
      reader.fail(line_no,
                  "expected 3 values (x,y,radius), found " + std::to_string(fields.size()));
    }
    const double x = reader.parse(fields[0], line_no, "x");
    const double y = reader.parse(fields[1], line_no, "y");
    const double r = reader.parse(fields[2], line_no, "radius");
    if (!(r > 0.0)) reader.fail(line_no, "radius must be positive, found " + number(r));
    if (lines) lines->push_back(line_no);
    p.centres.push_back({x, y});
    p.radii.push_back(r);
  }
  if (in.bad()) reader.fail(line_no, "read error");
  if (!have_header) {
    reader.fail(line_no, have_period ? "missing header row 'x,y,radius'"
                                     : "missing '# period_x = <L_x>' line and header row");
  }
  if (p.centres.empty()) reader.fail(line_no, "no disks: the file has no row after the header");
  return p;
}

}  // namespace compacta
