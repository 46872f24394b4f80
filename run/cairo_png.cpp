#include "cairo_png.hpp"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace compacta::cairo_png {

void write_png(cairo_t* cr, cairo_surface_t* surface, const std::string& path) {
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error(std::string("cairo: ") + cairo_status_to_string(cairo_status(cr)));
  }
  cairo_surface_flush(surface);
  const std::string tmp = path + ".tmp";
  const cairo_status_t written = cairo_surface_write_to_png(surface, tmp.c_str());
  if (written != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + tmp + ": " + cairo_status_to_string(written));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
}

}  // namespace compacta::cairo_png
