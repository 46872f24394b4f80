#include "vtk_xml.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace compacta::vtk_xml {

void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, r.ptr);
}

void append_number(std::string& out, long long v) {
  out += std::to_string(v);
}

// rename is atomic within a directory; fsync first so the data are on disk before the name.
void write_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) {
    throw std::runtime_error("cannot open " + tmp + " for writing: " + std::strerror(errno));
  }
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size() &&
                  std::fflush(f) == 0 && fsync(fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) throw std::runtime_error("cannot write " + tmp);
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

void append_header(std::string& out, double time) {
  out += "<?xml version=\"1.0\"?>\n";
  out += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n";
  out += "  <PolyData>\n";
  // ParaView reads the simulation time of a single file from the TimeValue field.
  out += "    <FieldData>\n";
  append_array(out, "Float64", "TimeValue", 1, 1, [&](std::size_t, int) { return time; });
  out += "    </FieldData>\n";
}

void append_footer(std::string& out) {
  out += "    </Piece>\n";
  out += "  </PolyData>\n";
  out += "</VTKFile>\n";
}

void append_cells(std::string& out, const char* element, std::size_t cells, int points_per_cell) {
  const auto ppc = static_cast<long long>(points_per_cell);
  out += "      <";
  out += element;
  out += ">\n";
  append_array(out, "Int64", "connectivity", 1, cells * static_cast<std::size_t>(ppc),
               [](std::size_t k, int) { return static_cast<long long>(k); });
  append_array(out, "Int64", "offsets", 1, cells,
               [&](std::size_t k, int) { return (static_cast<long long>(k) + 1) * ppc; });
  out += "      </";
  out += element;
  out += ">\n";
}

void append_xml_attribute(std::string& out, const std::string& text) {
  for (const char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += ch;
    }
  }
}

}  // namespace compacta::vtk_xml
