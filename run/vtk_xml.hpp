// The pieces of a VTK XML PolyData file (.vtp, ASCII, version 1.0) that the 2D and the 3D
// ParaView outputs share (output_vtk.hpp, output_vtk_3d.hpp): shortest round-trip numbers, the
// header with the TimeValue field, data arrays, the cells of consecutive points, XML escaping and
// the atomic write (tmp file, fsync, rename). Formats: docs/formats-vtk-png.md.
#pragma once

#include <cstddef>
#include <string>

namespace compacta::vtk_xml {

// Shortest decimal that parses back to the same double (exact round trip through ASCII).
void append_number(std::string& out, double v);
void append_number(std::string& out, long long v);

// The file appears complete or not at all: written to path.tmp, flushed to disk, renamed.
void write_atomically(const std::string& path, const std::string& content);

// One <DataArray> of `components` values per tuple, produced by value(k, c); name nullptr: no
// Name attribute (the Points array).
template <class Value>
void append_array(std::string& out, const char* type, const char* name, int components,
                  std::size_t tuples, Value value) {
  out += "        <DataArray type=\"";
  out += type;
  out += '"';
  if (name != nullptr) {
    out += " Name=\"";
    out += name;
    out += '"';
  }
  // NumberOfTuples is required for field data (VTK reads no values without it).
  out += " NumberOfComponents=\"" + std::to_string(components) + "\" NumberOfTuples=\"" +
         std::to_string(tuples) + "\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < tuples; ++k) {
    out += "          ";
    for (int c = 0; c < components; ++c) {
      if (c > 0) out += ' ';
      append_number(out, value(k, c));
    }
    out += '\n';
  }
  out += "        </DataArray>\n";
}

// <?xml …>, <VTKFile type="PolyData">, <PolyData> and the TimeValue field data.
void append_header(std::string& out, double time);
// </Piece>, </PolyData>, </VTKFile>.
void append_footer(std::string& out);
// Cells of `points_per_cell` consecutive points each (element "Verts": 1, "Lines": 2).
void append_cells(std::string& out, const char* element, std::size_t cells, int points_per_cell);
// text with & < > " escaped, for an attribute value.
void append_xml_attribute(std::string& out, const std::string& text);

}  // namespace compacta::vtk_xml
